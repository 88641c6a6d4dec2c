#include "worker/worker_cli.h"

#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/command_line.h"
#include "common/logging.h"
#include "common/text_format.h"
#include "worker/service.h"

namespace molecube {

namespace {

// The flags, into `options` and `log_level`.
void AddWorkerOptions(CLI::App& app, WorkerOptions* options, std::string* log_level) {
  app.add_option("--connect", options->endpoint,
                 "the master's endpoint, e.g. tcp://master-host:5555 or ipc:///tmp/run.sock")
      ->required();
  app.add_option("--threads", options->threads, "simulation threads (default: cores)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--capacity", options->capacity,
                 "tasks held at once, running plus queued (default: threads + 1)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--master-timeout", options->master_timeout_s,
                 "seconds without a connection to the master before giving up (exit 3)")
      ->check(CLI::Range(0.1, 1e7));
  app.add_option("--heartbeat-ms", options->heartbeat_ms, "heartbeat interval")
      ->check(CLI::Range(10, 60000));
  app.add_option("--liveness-ms", options->liveness_ms,
                 "a connection without traffic this long is dead; reconnects follow, 1 s "
                 "rising to 32 s apart")
      ->check(CLI::Range(50, 600000));
  app.add_option("--synthetic-ms", options->synthetic_ms,
                 "load tests: no physics; each task waits this many ms and gets a "
                 "pseudo-fitness from its genome hash")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--curve-secret", options->curve_secret_file,
                 "this worker's CURVE key pair file (molecube-master keygen makes one; mode 0600)")
      ->check(CLI::ExistingFile);
  app.add_option("--master-key", options->master_key_file,
                 "the master's public key file (RUN_DIR/master.public, or the one it was given)")
      ->check(CLI::ExistingFile);
  app.add_option("--health-file", options->health_file,
                 "rewrite this file every heartbeat with 'connected' or 'disconnected' and the "
                 "time, for liveness and readiness probes");
  app.add_option("--log-level", *log_level, "trace, debug, info, warn, error or off");
}

}  // namespace

int WorkerMain(int argc, char** argv, WorkerHooks hooks) {
  CLI::App app{
      "molecube-worker: evaluates molecube creatures for a molecube-master.\n"
      "Connects to the master's endpoint, simulates the genomes it is sent in Bullet in\n"
      "--threads threads, and returns their fitness. Stateless: start and stop as many as\n"
      "you like, on any host that reaches the master. SIGTERM or Ctrl-C: running tasks\n"
      "finish, queued ones are handed back.\n"
      "Exit codes (docs/protocol.md): 0 told to stop (by the master, SIGTERM or Ctrl-C);\n"
      "1 a runtime failure; 2 bad input (a flag, a key file); 3 no connection to the master\n"
      "for --master-timeout seconds; 4 the master speaks another protocol version; 5 the\n"
      "master found that this host's simulator gives other bits."};
  WorkerOptions options;
  options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string log_level = "info";
  AddWorkerOptions(app, &options, &log_level);
  if (const std::optional<int> exit = ParseFlags(app, argc, argv))
    return *exit;
  options.result_filter = std::move(hooks.result_filter);
  options.sim_config_filter = std::move(hooks.sim_config_filter);
  try {
    SetUpLogging(log_level);
  } catch (const std::exception& e) {
    std::cerr << "molecube-worker: " << e.what() << "\n";
    return 2;
  }
  StopToken stop;
  const StopOnSignals signals(stop);
  try {
    return RunWorker(options, &stop);
  } catch (const InputError& e) {
    spdlog::critical("molecube-worker: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("molecube-worker: {}", e.what());
    return 1;
  }
}

}  // namespace molecube
