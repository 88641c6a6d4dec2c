// libFuzzer target: any bytes as a genome, as a worker receives one (a
// molecube.v1.Genome) and as a user writes one (text or JSON). Decoding and
// the validity check never crash; a valid genome survives a round trip.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/body_codec.h"
#include "common/genome_file.h"
#include "common/proto_codec.h"
#include "common/text_format.h"
#include "common/validity.h"

namespace {

void CheckAndRoundTrip(const molecube::Genome& genome) {
  const molecube::Validity v = molecube::CheckGenome(genome, {1, 64, 6}, {});
  if (!v.ok())
    return;
  molecube::Genome again;
  if (!molecube::GenomeFromProto(molecube::GenomeToProto(genome), 64, &again).ok() ||
      !(again == genome)) {
    std::abort();  // a valid genome must survive the wire
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  molecube::v1::Genome proto;
  if (proto.ParseFromString(bytes)) {
    molecube::Genome genome;
    if (molecube::GenomeFromProto(proto, 64, &genome).ok())
      CheckAndRoundTrip(genome);
  }
  for (auto parse : {molecube::ParseGenomeText, molecube::ParseGenomeJson}) {
    try {
      CheckAndRoundTrip(parse(bytes, "fuzz", 64));
    } catch (const molecube::InputError&) {
    }
  }
  return 0;
}
