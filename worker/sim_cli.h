// molecube-sim's command line: evaluates genomes in this process, the quick
// way to look at one creature's fitness or to size a machine (--random).
// Parses the flags, runs, and returns the exit code.
#pragma once

namespace molecube {

int SimMain(int argc, char** argv);

}  // namespace molecube
