// molecube-view's command line: replays one creature in 3D with the
// simulator the workers use, in a window or headless (PNG frames, GIF,
// MP4), and prints the fitness it saw, compared bit for bit with the stored
// one. Parses the flags, runs, and returns the exit code.
#pragma once

namespace molecube::view {

int ViewMain(int argc, char** argv);

}  // namespace molecube::view
