#include "common/body_codec.h"

#include <bit>
#include <cctype>

#include <fmt/format.h>

namespace molecube {

namespace {

constexpr uint32_t kTypeShift = 12;
constexpr uint32_t kOrientationShift = 8;
constexpr uint32_t kUnusedMask = 0x00C0;
constexpr uint32_t kChildMask = 0x003F;

Validity Invalid(InvalidReason reason, std::string detail) {
  return Validity{reason, std::move(detail)};
}

}  // namespace

uint16_t EncodeWord(const Module& module) {
  return static_cast<uint16_t>(
      (static_cast<uint32_t>(module.type) << kTypeShift) |
      (static_cast<uint32_t>(module.orientation & 0xF) << kOrientationShift) |
      (module.child_mask & kChildMask));
}

std::vector<uint16_t> EncodeBody(const Genome& genome, int gene_length) {
  std::vector<uint16_t> words;
  words.reserve(std::max<size_t>(genome.modules.size(), gene_length));
  for (const Module& module : genome.modules)
    words.push_back(EncodeWord(module));
  while (static_cast<int>(words.size()) < gene_length)
    words.push_back(0);
  return words;
}

Validity DecodeBody(std::span<const uint32_t> words, int gene_length, Genome* genome) {
  genome->modules.clear();
  if (gene_length > 0 && static_cast<int>(words.size()) > gene_length) {
    return Invalid(InvalidReason::kGeneTooLong,
                   fmt::format("{} words, the gene holds {}", words.size(), gene_length));
  }
  if (words.empty())
    return Invalid(InvalidReason::kEmptyBody, "the body has no word");
  size_t needed = 1;  // slots the pre-order walk has opened so far
  for (size_t i = 0; i < needed; ++i) {
    if (i >= words.size()) {
      return Invalid(InvalidReason::kTruncatedTree,
                     fmt::format("the child masks need at least {} words but the body has {}",
                                 needed, words.size()));
    }
    const uint32_t word = words[i];
    if (word > 0xFFFF) {
      return Invalid(InvalidReason::kWordOutOfRange,
                     fmt::format("word {} is {} (0x{:x}), above 0xffff", i, word, word));
    }
    const uint32_t type = word >> kTypeShift;
    const uint32_t orientation = (word >> kOrientationShift) & 0xF;
    if (type > 1) {
      return Invalid(InvalidReason::kReservedModuleType,
                     fmt::format("word {} (0x{:04x}): module type {} is reserved "
                                 "(0 molecube, 1 passive)",
                                 i, word, type));
    }
    if (type == 0 && orientation > 3) {
      return Invalid(InvalidReason::kBadOrientation,
                     fmt::format("word {} (0x{:04x}): molecube orientation {} is not in 0-3", i,
                                 word, orientation));
    }
    if (type == 1 && orientation != 0) {
      return Invalid(
          InvalidReason::kBadOrientation,
          fmt::format("word {} (0x{:04x}): passive module with orientation {}, must be 0", i, word,
                      orientation));
    }
    if (word & kUnusedMask) {
      return Invalid(InvalidReason::kUnusedBitsSet,
                     fmt::format("word {} (0x{:04x}): bits 6-7 are set, must be 0", i, word));
    }
    Module module;
    module.type = static_cast<ModuleType>(type);
    module.orientation = static_cast<uint8_t>(orientation);
    module.child_mask = static_cast<uint8_t>(word & kChildMask);
    genome->modules.push_back(module);
    needed += std::popcount(module.child_mask);
  }
  for (size_t i = needed; i < words.size(); ++i) {
    if (words[i] != 0) {
      genome->modules.clear();
      return Invalid(InvalidReason::kTrailingModules,
                     fmt::format("word {} (0x{:04x}) follows the end of the tree ({} modules); "
                                 "words after the tree must be 0",
                                 i, words[i], needed));
    }
  }
  return {};
}

std::string BodyToHex(std::span<const uint16_t> words) {
  std::string hex;
  hex.reserve(words.size() * 4);
  for (uint16_t word : words)
    hex += fmt::format("{:04x}", word);
  return hex;
}

Validity BodyFromHex(const std::string& hex, std::vector<uint32_t>* words) {
  words->clear();
  std::string digits;
  for (size_t i = 0; i < hex.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(hex[i]);
    if (std::isspace(c))
      continue;
    if (!std::isxdigit(c)) {
      return Invalid(
          InvalidReason::kWordOutOfRange,
          fmt::format("hex body: character '{}' at position {} is not a hex digit", hex[i], i));
    }
    digits += static_cast<char>(c);
  }
  if (digits.size() % 4 != 0) {
    return Invalid(
        InvalidReason::kTruncatedTree,
        fmt::format("hex body: {} hex digits, not a multiple of 4 (4 per word)", digits.size()));
  }
  for (size_t i = 0; i < digits.size(); i += 4) {
    words->push_back(static_cast<uint32_t>(std::stoul(digits.substr(i, 4), nullptr, 16)));
  }
  return {};
}

}  // namespace molecube
