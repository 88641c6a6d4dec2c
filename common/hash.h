// A stable content hash of a genome: the same body and directives give the
// same 64-bit value on every machine and build (XXH3 over a fixed
// little-endian serialization). Used to break ranking ties and to name
// genomes. Pure; thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/genome.h"

namespace molecube {

// The controller kind's own hash if it has one (ControllerKind::hash:
// SINE's, fixed since the first run store), else the generic form: the
// kind's hash_id byte, then per module its body word, the gene's size and
// its values as 16-bit, all little-endian. Precondition: the kind is
// registered (the codecs refuse any other).
uint64_t GenomeHash(const Genome& genome);
// XXH3 of raw bytes, for digests built on top of genome hashes.
uint64_t HashBytes(std::span<const uint8_t> bytes);
// For a kind's own hash: the XXH3 of `size` bytes that fill(begin) writes
// from begin, in a buffer of that exact size (on the stack for any usual
// body: the master hashes every child it breeds).
template <class Fill>
uint64_t HashOfBytes(size_t size, Fill fill) {
  uint8_t on_stack[4096];
  std::vector<uint8_t> on_heap;
  uint8_t* begin = on_stack;
  if (size > sizeof on_stack) {
    on_heap.resize(size);
    begin = on_heap.data();
  }
  fill(begin);
  return HashBytes({begin, size});
}
// Writes `bytes` bytes of `value`, little-endian, at *out, and moves it on.
inline void PutLittleEndian(uint8_t** out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i)
    *(*out)++ = static_cast<uint8_t>(value >> (8 * i));
}
// 16 lower-case hex digits.
std::string HashToHex(uint64_t hash);

}  // namespace molecube
