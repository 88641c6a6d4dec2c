// molecube-sim: evaluates genomes in this process, the quick way to look at
// one creature's fitness or to size a machine (--random). The work is
// worker/sim_command.cc; this is its command line.
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "common/command_line.h"
#include "worker/sim_command.h"

// NOLINTNEXTLINE(bugprone-exception-escape): only a broken std::cerr in the handler throws
int main(int argc, char** argv) {
  CLI::App app{
      "Evaluates molecube creatures in this process: builds each in Bullet, rests 5 s, moves\n"
      "15 s, and prints fitness (paper eq. 2, module units), status, modules, steps, wall time.\n"
      "With robust fitness (sim config trials.count > 1) every trial runs and the fitness is\n"
      "their aggregate.\n"
      "Exit codes: 0 evaluated; 1 an invalid genome, or a runtime failure; 2 bad input (a\n"
      "file, a flag or a config)."};
  try {
    molecube::SimOptions options;
    molecube::AddSimOptions(app, &options);
    if (const std::optional<int> exit = molecube::ParseFlags(app, argc, argv))
      return *exit;
    return molecube::RunSim(options);
  } catch (...) {  // RunSim reports its own; this is the parser's, or memory
    std::cerr << "molecube-sim: an unexpected failure\n";
    return 1;
  }
}
