// Helper programs the project's processes start and wait for: the replay
// helper of the dashboard (molecube-sim), the report's pictures
// (molecube-view), found beside the running executable.
#pragma once

#include <string>
#include <vector>

namespace molecube {

// `name` next to the running executable (build/bin/, or /usr/bin/).
std::string SiblingExecutable(const std::string& name);

// Runs argv[0] (a path, or a name looked up in PATH; no shell) and waits: its exit code,
// or -1 when it could not be started or died of a signal. Its stdout and
// stderr go to `log_path`.
int RunProgram(const std::vector<std::string>& argv, const std::string& log_path);

}  // namespace molecube
