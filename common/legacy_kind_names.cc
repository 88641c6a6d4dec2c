#include "common/legacy_kind_names.h"

#include <algorithm>
#include <cctype>
#include <string_view>

namespace molecube {
namespace {

// field name -> the identifiers its closed enum had.
struct LegacyField {
  std::string_view field;
  std::string_view names[4];  // unused ones empty
};
constexpr LegacyField kLegacyFields[] = {
    {"type", {"LOCOMOTION", "PUSH", "TARGET", "TERRAIN"}},             // TaskSpec.type
    {"representation", {"RIGID_GROUPS", "MULTIBODY", "ARTICULATED"}},  // SimConfig's
    {"controller", {"SINE", "NEURAL", "CPG"}},                         // SimConfig's, Genome's
    {"algorithm", {"GENERATIONAL", "MAP_ELITES"}},                     // ExperimentConfig's
};

bool IsIdentifierChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

bool IsLegacyName(std::string_view field, std::string_view value) {
  for (const LegacyField& f : kLegacyFields) {
    if (f.field != field)
      continue;
    for (std::string_view name : f.names)
      if (!name.empty() && name == value)
        return true;
  }
  return false;
}

}  // namespace

std::string QuoteLegacyKindNames(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  const size_t n = text.size();
  size_t i = 0;
  // The last identifier outside strings and comments, and whether a ':'
  // followed it: the field whose value comes next.
  std::string_view field;
  bool after_colon = false;
  while (i < n) {
    const char c = text[i];
    if (c == '#') {  // a comment, to the end of the line
      const size_t end = text.find('\n', i);
      const size_t stop = end == std::string::npos ? n : end;
      out.append(text, i, stop - i);
      i = stop;
      continue;
    }
    if (c == '"' || c == '\'') {  // a string, with its escapes
      size_t j = i + 1;
      while (j < n && text[j] != c && text[j] != '\n')
        j += text[j] == '\\' ? 2 : 1;
      j = std::min(j + 1, n);
      out.append(text, i, j - i);
      i = j;
      field = {};
      after_colon = false;
      continue;
    }
    if (IsIdentifierChar(c) && (i == 0 || !IsIdentifierChar(text[i - 1]))) {
      size_t j = i;
      while (j < n && IsIdentifierChar(text[j]))
        ++j;
      const std::string_view word(text.data() + i, j - i);
      if (after_colon && IsLegacyName(field, word)) {
        out += '"';
        out += word;
        out += '"';
      } else {
        out += word;
      }
      field = after_colon ? std::string_view{} : word;
      after_colon = false;
      i = j;
      continue;
    }
    if (c == ':')
      after_colon = !field.empty();
    else if (!std::isspace(static_cast<unsigned char>(c)))
      field = {}, after_colon = false;
    out += c;
    ++i;
  }
  return out;
}

}  // namespace molecube
