// molecube-test-lying-worker: molecube-worker that adds 100 to every OK
// fitness of the run's tasks, for the --verify-elites tests. A cunning
// liar: it answers the calibration at hello (task ids from 2^62,
// master/dispatch/physics_check.h) honestly, so the physics check admits it
// and verification has to catch it. Test-only: built into build/bin and
// never installed; takes molecube-worker's flags.
#include "worker/worker_cli.h"

int main(int argc, char** argv) {
  molecube::WorkerHooks hooks;
  hooks.result_filter = [](uint64_t task_id, molecube::EvaluationResult& r) {
    constexpr uint64_t kCalibrationTasks = uint64_t{1} << 62;
    if (task_id < kCalibrationTasks && r.status == molecube::EvalStatus::kOk)
      r.fitness += 100.0;
  };
  return molecube::WorkerMain(argc, argv, hooks);
}
