// molecube-view's work, under its command line (view_main.cc): replays one
// creature in 3D with the simulator the workers use, in a window or
// headless (PNG frames, GIF, MP4), and prints the fitness it saw, compared
// bit for bit with the stored one.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace molecube::view {

inline constexpr const char* kKeys =
    "Keys: space pause/play, . step (paused), , step back, r restart, + faster, - slower,\n"
    "f follow the creature on/off, q or Esc quit. Mouse: drag to orbit, wheel or right-drag\n"
    "to zoom.";

struct Options {
  std::string genome_path;
  std::string sim_config_path;
  std::string run_dir;
  std::optional<int> rank, generation;
  std::optional<uint64_t> id;
  std::string cell;  // MAP-Elites: "I,J": the elite of the cell with these bins
  int trial = 0;
  std::string png, frames_dir, gif, mp4;
  std::optional<double> at;
  double fps = 30;
  int width = 960, height = 600;
  double speed = 1.0;
  std::string log_level = "warn";
};

// The flags, into `options`.
void AddOptions(CLI::App& app, Options* options);
// Shows the creature as `options` say (GLUT takes its own flags from argc
// and argv); returns the exit code (0 shown and the fitness matches; 1 it
// differs, the creature is not valid, or a runtime failure; 2 bad input or
// no X display), each failure printed.
int Run(int& argc, char** argv, const Options& options);

}  // namespace molecube::view
