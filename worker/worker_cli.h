// molecube-worker's command line, shared with the test-only worker builds:
// parses the flags, serves, and returns the exit code.
#pragma once

#include <functional>

#include "common/evaluation.h"

namespace molecube {

// result_filter: WorkerOptions::result_filter (none in molecube-worker).
int WorkerMain(int argc, char** argv, std::function<void(EvaluationResult&)> result_filter = {});

}  // namespace molecube
