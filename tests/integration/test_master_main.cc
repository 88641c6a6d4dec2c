// molecube-test-master: molecube-master with points where it stops itself
// (SIGSTOP), for the crash tests, which then kill it exactly there instead of
// racing a log line; and a CURVE handler that fails on purpose. Test-only:
// built into build/bin beside the real programs (so its local workers are
// found) and never installed. Its own flags come first and are removed
// before the master's parse the rest:
//   --stop-after-saved G       after trial results of generation G are saved
//   --stop-in-checkpoint G     inside the checkpoint transaction of generation G
//   --stop-after-checkpoint G  once generation G is committed
//   --zap-fail-after N         the CURVE handler fails after N requests
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include "master/master_cli.h"

namespace {

// The hook that stops this process the first time it fires for `generation`.
std::function<void(int)> StopAt(int generation, const char* where) {
  return [generation, where, fired = false](int g) mutable {
    if (g != generation || fired)
      return;
    fired = true;
    spdlog::info("test build: stopping {} of generation {} (pid {})", where, g, getpid());
    spdlog::default_logger()->flush();
    std::raise(SIGSTOP);
  };
}

}  // namespace

int main(int argc, char** argv) {
  molecube::MasterHooks hooks;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const bool ours = flag == "--stop-after-saved" || flag == "--stop-in-checkpoint" ||
                      flag == "--stop-after-checkpoint" || flag == "--zap-fail-after";
    if (!ours) {
      rest.push_back(argv[i]);
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << "molecube-test-master: " << flag << " needs a number\n";
      return 2;
    }
    const int n = std::atoi(argv[++i]);
    if (flag == "--stop-after-saved")
      hooks.results_saved = StopAt(n, "after saving results");
    if (flag == "--stop-in-checkpoint")
      hooks.inside_checkpoint = StopAt(n, "inside the checkpoint");
    if (flag == "--stop-after-checkpoint")
      hooks.checkpoint_done = StopAt(n, "after the checkpoint");
    if (flag == "--zap-fail-after")
      hooks.zap_fail_after = n;
  }
  rest.push_back(nullptr);
  return molecube::MasterMain(static_cast<int>(rest.size()) - 1, rest.data(), hooks);
}
