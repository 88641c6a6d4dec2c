// molecube-test-other-physics-worker: molecube-worker whose simulator
// differs from the real one's in the last bits, as a worker built against
// another libbullet or by another compiler would: gravity is one part in
// 10^6 stronger in every sim config it is sent (a few ulp of Bullet's
// float; one part in 10^9 vanishes in the rounding to float). For the physics check at
// hello (tests/integration/test_service.py, OtherPhysics). Test-only: built
// into build/bin and never installed; takes molecube-worker's flags.
#include "worker/worker_cli.h"

int main(int argc, char** argv) {
  molecube::WorkerHooks hooks;
  hooks.sim_config_filter = [](molecube::SimConfig& config) {
    config.gravity_m_s2 *= 1 + 1e-6;
  };
  return molecube::WorkerMain(argc, argv, hooks);
}
