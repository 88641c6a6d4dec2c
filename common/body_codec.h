// The paper's 16-bit body words, depth-first (layout in docs/model.md and in
// proto/molecube/v1/genome.proto), to and from the genome model, and the
// packed hex form of a body ("0024a000..." : 4 hex digits per word).
// Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/genome.h"
#include "common/validity.h"

namespace molecube {

uint16_t EncodeWord(const Module& module);

// The body as words, padded with zero words to gene_length (when longer
// than the body). Directives are not part of the words.
std::vector<uint16_t> EncodeBody(const Genome& genome, int gene_length = 0);

// Decodes words into genome->modules (directives left empty). Fails with the
// reason and the word index when a word is above 0xFFFF, has a reserved
// type, a bad orientation or bits 6-7 set, when the masks need more words
// than there are (truncated), when a non-zero word follows the tree, or when
// there are more than gene_length words (gene_length 0: no limit).
Validity DecodeBody(std::span<const uint32_t> words, int gene_length, Genome* genome);

// 4 lower-case hex digits per word, no separator.
std::string BodyToHex(std::span<const uint16_t> words);
// Parses BodyToHex's form (upper case and whitespace accepted).
Validity BodyFromHex(const std::string& hex, std::vector<uint32_t>* words);

}  // namespace molecube
