#include "common/hash.h"

#include <vector>

#include <fmt/format.h>
#include <xxhash.h>

#include "common/body_codec.h"
#include "common/directive.h"

namespace molecube {

namespace {

// Appends `bytes` bytes of `value`, little-endian, at *out.
void PutLittleEndian(uint8_t** out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i)
    *(*out)++ = static_cast<uint8_t>(value >> (8 * i));
}

}  // namespace

uint64_t HashBytes(std::span<const uint8_t> bytes) {
  return XXH3_64bits(bytes.data(), bytes.size());
}

uint64_t GenomeHash(const Genome& genome) {
  // The serialization is ours, fixed. SINE, as since the first run store:
  // word, term count, then each term's three steps as 32-bit two's
  // complement, all little-endian, so its hashes (and the runs' digests)
  // never change. Every other controller: its type byte first, then per
  // module the word, the gene's size and its values as 16-bit. Written into
  // a buffer of its exact size (on the stack for any usual body: the master
  // hashes every child it breeds).
  const bool sine = genome.controller == ControllerType::kSine;
  size_t size = sine ? 0 : 1;
  for (const Module& module : genome.modules)
    size += 4 + (sine ? 4 : 2) * static_cast<size_t>(module.gene.size());
  uint8_t on_stack[4096];
  std::vector<uint8_t> on_heap;
  uint8_t* begin = on_stack;
  if (size > sizeof on_stack) {
    on_heap.resize(size);
    begin = on_heap.data();
  }
  uint8_t* out = begin;
  if (!sine)
    PutLittleEndian(&out, static_cast<uint8_t>(genome.controller), 1);
  for (const Module& module : genome.modules) {
    PutLittleEndian(&out, EncodeWord(module), 2);
    if (sine) {
      PutLittleEndian(&out, static_cast<uint64_t>(SineTermCount(module.gene)), 2);
      for (int v : module.gene)
        PutLittleEndian(&out, static_cast<uint32_t>(v), 4);
    } else {
      PutLittleEndian(&out, static_cast<uint64_t>(module.gene.size()), 2);
      for (int v : module.gene)
        PutLittleEndian(&out, static_cast<uint16_t>(v), 2);
    }
  }
  return XXH3_64bits(begin, size);
}

std::string HashToHex(uint64_t hash) {
  return fmt::format("{:016x}", hash);
}

}  // namespace molecube
