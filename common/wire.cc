#include "common/wire.h"

#include <fmt/format.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include "common/hash.h"

namespace molecube {

std::string EncodeEnvelope(const v1::Envelope& envelope) {
  if (envelope.has_protocol_version()) {  // not ours to send: replaced
    v1::Envelope copy = envelope;
    copy.set_protocol_version(kProtocolVersion);
    return copy.SerializeAsString();
  }
  // Two encodings one after the other parse as one message (protobuf's
  // merge), so the version is written first, as the serializer would, and
  // the body after it without copying the envelope (a frame of tasks is
  // large).
  v1::Envelope version;
  version.set_protocol_version(kProtocolVersion);
  std::string bytes = version.SerializeAsString();
  envelope.AppendToString(&bytes);
  return bytes;
}

bool DecodeEnvelope(std::string_view frame, v1::Envelope* envelope, std::string* error) {
  if (frame.size() > kMaxMessageBytes) {
    *error = fmt::format("oversized frame of {} bytes (limit {})", frame.size(), kMaxMessageBytes);
    return false;
  }
  if (!envelope->ParseFromArray(frame.data(), static_cast<int>(frame.size()))) {
    *error = fmt::format("a frame of {} bytes that is not a molecube.v1.Envelope", frame.size());
    return false;
  }
  if (!envelope->has_protocol_version()) {
    *error = "an envelope without a protocol version";
    return false;
  }
  if (envelope->body_case() == v1::Envelope::BODY_NOT_SET &&
      envelope->protocol_version() == kProtocolVersion) {
    *error = "an envelope without a body (or with a body this build does not know)";
    return false;
  }
  return true;
}

uint64_t SimConfigHash(const v1::SimConfig& config) {
  std::string bytes;
  google::protobuf::io::StringOutputStream stream(&bytes);
  google::protobuf::io::CodedOutputStream out(&stream);
  out.SetSerializationDeterministic(true);
  config.SerializeToCodedStream(&out);
  out.Trim();
  return HashBytes({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
}

}  // namespace molecube
