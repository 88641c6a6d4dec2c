// molecube-master's command line, shared with the test-only master build:
// parses the flags and subcommands, runs, and returns the exit code.
#pragma once

#include "master/experiment.h"

namespace molecube {

// hooks: MasterOptions::hooks (none in molecube-master).
int MasterMain(int argc, char** argv, const MasterHooks& hooks = {});

}  // namespace molecube
