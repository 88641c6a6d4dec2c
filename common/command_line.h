// The programs' command lines end the same way on a bad flag: CLI11's own
// message, and exit 2 (bad input) rather than CLI11's internal codes (105,
// 106, 109, ...), so that scripts can tell bad input from a failure.
// Header-only over CLI11: a program that parses flags links CLI11 anyway.
#pragma once

#include <optional>

#include <CLI/CLI.hpp>

namespace molecube {

inline constexpr int kBadFlagExitCode = 2;

// Parses the flags into `app`. Nullopt: go on. Otherwise the program ends
// with the code returned: 0 after --help, kBadFlagExitCode after a bad
// flag, each with CLI11's text printed.
inline std::optional<int> ParseFlags(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::Success& e) {  // --help and its kind: not a failure
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return kBadFlagExitCode;
  }
}

}  // namespace molecube
