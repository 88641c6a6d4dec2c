// molecube-worker's command line, shared with the test-only worker builds:
// parses the flags, serves, and returns the exit code.
#pragma once

#include <functional>

#include "common/evaluation.h"
#include "common/sim_config.h"

namespace molecube {

// What a test-only build changes (WorkerOptions); molecube-worker: nothing.
struct WorkerHooks {
  std::function<void(uint64_t task_id, EvaluationResult&)> result_filter;
  std::function<void(SimConfig&)> sim_config_filter;
};
int WorkerMain(int argc, char** argv, WorkerHooks hooks = {});

}  // namespace molecube
