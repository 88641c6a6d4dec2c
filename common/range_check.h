// Range checks of config fields that read as a table: field name (as the
// schema spells it), value, low, high, one line each; "" when in range,
// else the field, its value and the range, for the user to fix.
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>

#include <fmt/format.h>

namespace molecube {

// value in [low, high].
inline std::string OutOfRange(const char* name, double value, double low, double high) {
  if (std::isfinite(value) && value >= low && value <= high)
    return "";
  return fmt::format("{} = {} is outside [{}, {}]", name, value, low, high);
}

// value in (0, high].
inline std::string Positive(const char* name, double value, double high) {
  if (std::isfinite(value) && value > 0 && value <= high)
    return "";
  return fmt::format("{} = {} is outside (0, {}]", name, value, high);
}

// Unsigned schema fields land in int members: a huge value saturates, so
// that the range check reports it instead of wrapping to something
// plausible. For the codecs.
inline int ToInt(uint32_t value) {
  return value > 0x7FFFFFFFu ? 0x7FFFFFFF : static_cast<int>(value);
}

// The first non-empty error of the list, or "".
inline std::string FirstError(std::initializer_list<std::string> errors) {
  for (const std::string& error : errors)
    if (!error.empty())
      return error;
  return "";
}

}  // namespace molecube
