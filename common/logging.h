// Logging setup shared by every executable: spdlog to stderr, with the
// level from --log-level or the MOLECUBE_LOG environment variable.
#pragma once

#include <string>

namespace molecube {

// level: trace, debug, info, warn, error, off. An unknown level throws
// std::invalid_argument naming it.
void SetUpLogging(const std::string& level);

// A live progress line is on the terminal now (or not): the next log line
// erases it first.
void SetLiveLineDrawn(bool drawn);

}  // namespace molecube
