// libFuzzer target: any bytes as a frame on the master's or the worker's
// socket. Decoding never crashes, and a decoded envelope re-encodes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/wire.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  molecube::v1::Envelope envelope;
  std::string error;
  if (molecube::DecodeEnvelope({reinterpret_cast<const char*>(data), size}, &envelope, &error)) {
    (void)molecube::EncodeEnvelope(envelope);
    if (envelope.has_task_batch() && envelope.task_batch().has_sim_config()) {
      (void)molecube::SimConfigHash(envelope.task_batch().sim_config());
    }
  }
  return 0;
}
