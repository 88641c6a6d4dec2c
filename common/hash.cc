#include "common/hash.h"

#include <fmt/format.h>
#include <xxhash.h>

#include "common/body_codec.h"
#include "common/check.h"
#include "common/controller.h"

namespace molecube {

uint64_t HashBytes(std::span<const uint8_t> bytes) {
  return XXH3_64bits(bytes.data(), bytes.size());
}

uint64_t GenomeHash(const Genome& genome) {
  // The serialization is ours, fixed: a run's digests are made of it.
  const ControllerKind* kind = FindControllerKind(genome.controller);
  MOLECUBE_CHECK(kind != nullptr, "controller {} is not registered", genome.controller);
  if (kind->hash != nullptr)
    return kind->hash(genome);
  size_t size = 1;
  for (const Module& module : genome.modules)
    size += 4 + 2 * static_cast<size_t>(module.gene.size());
  return HashOfBytes(size, [&](uint8_t* out) {
    PutLittleEndian(&out, kind->hash_id, 1);
    for (const Module& module : genome.modules) {
      PutLittleEndian(&out, EncodeWord(module), 2);
      PutLittleEndian(&out, static_cast<uint64_t>(module.gene.size()), 2);
      for (int v : module.gene)
        PutLittleEndian(&out, static_cast<uint16_t>(v), 2);
    }
  });
}

std::string HashToHex(uint64_t hash) {
  return fmt::format("{:016x}", hash);
}

}  // namespace molecube
