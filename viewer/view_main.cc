// molecube-view: replays one creature in 3D with the simulator the workers
// use, in a window or headless (PNG frames, GIF, MP4), and prints the
// fitness it saw, compared bit for bit with the stored one. The work is
// viewer/view_command.cc; this is its command line.
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "common/command_line.h"
#include "viewer/view_command.h"

// NOLINTNEXTLINE(bugprone-exception-escape): only a broken std::cerr in a handler throws
int main(int argc, char** argv) {
  CLI::App app{fmt::format(
      "molecube-view: replays a creature in 3D with the simulator the workers use, and prints\n"
      "the fitness it saw (compared bit for bit with the stored one for a run's creature).\n"
      "Orange and blue: the two halves of each molecube; grey: passive cubes; green cross: the\n"
      "start position; red: the path of the centre of mass. The grid is in module lengths.\n"
      "With connectors: green squares are welded faces, and the bar along the bottom marks\n"
      "each capture (green), release (blue) and break (red) in the motion phase.\n"
      "Headless (--png, --frames, --gif, --mp4): no window; needs an X display, e.g. xvfb-run "
      "-a.\n"
      "Exit codes: 0 shown (and the fitness matches); 1 the fitness differs, the creature is\n"
      "not valid, or a runtime failure; 2 bad input (a file, a flag) or no X display.\n{}",
      molecube::view::kKeys)};
  try {
    molecube::view::Options options;
    molecube::view::AddOptions(app, &options);
    if (const std::optional<int> exit = molecube::ParseFlags(app, argc, argv))
      return *exit;
    return molecube::view::Run(argc, argv, options);
  } catch (const std::exception& e) {
    std::cerr << "molecube-view: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "molecube-view: an unexpected failure\n";
    return 1;
  }
}
