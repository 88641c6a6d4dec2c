// molecube-test-lying-worker: molecube-worker that adds 100 to every OK
// fitness it returns, for the --verify-elites tests. Test-only: built into
// build/bin and never installed; takes molecube-worker's flags.
#include "worker/worker_cli.h"

int main(int argc, char** argv) {
  return molecube::WorkerMain(argc, argv, [](molecube::EvaluationResult& r) {
    if (r.status == molecube::EvalStatus::kOk) r.fitness += 100.0;
  });
}
