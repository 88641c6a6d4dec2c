// molecube-view: replays one creature in 3D with the simulator the workers
// use, in a window or headless (PNG frames, GIF, MP4), and prints the
// fitness it saw, compared bit for bit with the stored one.
#include "viewer/view_cli.h"

int main(int argc, char** argv) {
  return molecube::view::ViewMain(argc, argv);
}
