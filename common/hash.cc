#include "common/hash.h"

#include <vector>

#include <fmt/format.h>
#include <xxhash.h>

#include "common/body_codec.h"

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
  // The serialization is ours, fixed: word, term count, then each term's
  // three steps as 32-bit two's complement, all little-endian. Written
  // into a buffer of its exact size (on the stack for any usual body: the
  // master hashes every child it breeds).
  size_t size = 0;
  for (const Module& module : genome.modules)
    size += 4 + 12 * module.directive.terms.size();
  uint8_t on_stack[4096];
  std::vector<uint8_t> on_heap;
  uint8_t* begin = on_stack;
  if (size > sizeof on_stack) {
    on_heap.resize(size);
    begin = on_heap.data();
  }
  uint8_t* out = begin;
  for (const Module& module : genome.modules) {
    PutLittleEndian(&out, EncodeWord(module), 2);
    PutLittleEndian(&out, module.directive.terms.size(), 2);
    for (const SineTerm& t : module.directive.terms) {
      PutLittleEndian(&out, static_cast<uint32_t>(t.amplitude_steps), 4);
      PutLittleEndian(&out, static_cast<uint32_t>(t.frequency_steps), 4);
      PutLittleEndian(&out, static_cast<uint32_t>(t.phase_steps), 4);
    }
  }
  return XXH3_64bits(begin, size);
}

std::string HashToHex(uint64_t hash) {
  return fmt::format("{:016x}", hash);
}

}  // namespace molecube
