// Errors at three levels: assert() for internal assumptions (debug builds:
// the tests' sanitizer build), MOLECUBE_CHECK for broken invariants (always
// on: says what broke and where on stderr, as assert() does, then aborts,
// since going on would store wrong results), and exceptions (InputError,
// StoreError) for bad input.
#pragma once

#include <string>

#include <fmt/format.h>

namespace molecube {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition,
                              const std::string& detail);
}  // namespace molecube

// MOLECUBE_CHECK(condition, "format {}", args...): aborts when false.
#define MOLECUBE_CHECK(condition, ...)                                                   \
  do {                                                                                   \
    if (!(condition)) [[unlikely]] {                                                     \
      ::molecube::CheckFailed(__FILE__, __LINE__, #condition, fmt::format(__VA_ARGS__)); \
    }                                                                                    \
  } while (false)
