// A stable content hash of a genome: the same body and directives give the
// same 64-bit value on every machine and build (XXH3 over a fixed
// little-endian serialization). Used to break ranking ties and to name
// genomes. Pure; thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "common/genome.h"

namespace molecube {

uint64_t GenomeHash(const Genome& genome);
// XXH3 of raw bytes, for digests built on top of genome hashes.
uint64_t HashBytes(std::span<const uint8_t> bytes);
// 16 lower-case hex digits.
std::string HashToHex(uint64_t hash);

}  // namespace molecube
