// molecube-master: runs an evolution experiment. Owns the population and
// the genetic operators; workers (local children, remote processes, or
// both) simulate the creatures.
#include "master/master_cli.h"

int main(int argc, char** argv) {
  return molecube::MasterMain(argc, argv);
}
