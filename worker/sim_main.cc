// molecube-sim: evaluates genomes in this process, the quick way to look at
// one creature's fitness or to size a machine (--random).
#include "worker/sim_cli.h"

int main(int argc, char** argv) {
  return molecube::SimMain(argc, argv);
}
