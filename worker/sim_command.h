// molecube-sim's work, under its command line (sim_main.cc): evaluates a
// genome file (or --random creatures, to size a machine) in this process,
// prints the result as text or JSON, and records a replay on request.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace molecube {

struct SimOptions {
  std::string genome_path, sim_config_path, log_level, replay_path;
  std::string export_format, export_path;  // --export FORMAT -o FILE
  bool json = false;
  std::optional<int> random_modules;
  int count = 10;
  uint64_t seed = 1;
};

// The flags, into `options`.
void AddSimOptions(CLI::App& app, SimOptions* options);
// Evaluates as `options` say; returns the exit code (0 evaluated; 1 an
// invalid genome or a runtime failure; 2 bad input), each failure printed.
int RunSim(const SimOptions& options);

}  // namespace molecube
