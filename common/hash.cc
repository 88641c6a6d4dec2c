#include "common/hash.h"

#include <vector>

#include <fmt/format.h>
#include <xxhash.h>

#include "common/body_codec.h"

namespace molecube {

namespace {

void PutLittleEndian(std::vector<uint8_t>* out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i)
    out->push_back(static_cast<uint8_t>(value >> (8 * i)));
}

}  // namespace

uint64_t HashBytes(std::span<const uint8_t> bytes) {
  return XXH3_64bits(bytes.data(), bytes.size());
}

uint64_t GenomeHash(const Genome& genome) {
  // The serialization is ours, fixed: word, term count, then each term's
  // three steps as 32-bit two's complement, all little-endian.
  std::vector<uint8_t> bytes;
  bytes.reserve(genome.modules.size() * 32);
  for (const Module& module : genome.modules) {
    PutLittleEndian(&bytes, EncodeWord(module), 2);
    PutLittleEndian(&bytes, module.directive.terms.size(), 2);
    for (const SineTerm& t : module.directive.terms) {
      PutLittleEndian(&bytes, static_cast<uint32_t>(t.amplitude_steps), 4);
      PutLittleEndian(&bytes, static_cast<uint32_t>(t.frequency_steps), 4);
      PutLittleEndian(&bytes, static_cast<uint32_t>(t.phase_steps), 4);
    }
  }
  return XXH3_64bits(bytes.data(), bytes.size());
}

std::string HashToHex(uint64_t hash) {
  return fmt::format("{:016x}", hash);
}

}  // namespace molecube
