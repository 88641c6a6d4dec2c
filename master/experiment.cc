#include "master/experiment.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/text_format.h"
#include "master/dispatch/dispatcher.h"
#include "master/evolution/evolution.h"
#include "master/evolution/experiment_config.h"
#include "master/progress.h"
#include "master/summary.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void OnSignal(int) { Dispatcher::RequestStop(); }

ExperimentConfig LoadConfig(const MasterOptions& options) {
  ExperimentConfig config = LoadExperimentConfigFile(options.config_path);
  if (options.seed) config.seed = *options.seed;
  if (options.generations) config.stop.generations = *options.generations;
  if (options.population) config.population_size = *options.population;
  if (std::string error = ExperimentConfigError(config); !error.empty()) {
    throw InputError(fmt::format("{} with the command-line overrides: {}", options.config_path, error));
  }
  return config;
}

// ipc in the run dir for a local run (no port to pick, nothing exposed);
// loopback tcp when the path is too long for a unix socket.
std::string DefaultBind(const fs::path& run_dir) {
  const std::string path = fs::absolute(run_dir / "master.ipc").string();
  if (path.size() < 100) return "ipc://" + path;
  return "tcp://127.0.0.1:*";
}

bool IsLoopbackOrIpc(const std::string& endpoint) {
  return endpoint.starts_with("ipc://") || endpoint.starts_with("inproc://") ||
         endpoint.starts_with("tcp://127.") || endpoint.starts_with("tcp://localhost:") ||
         endpoint.starts_with("tcp://[::1]:");
}

}  // namespace

int RunMaster(const MasterOptions& options) {
  ExperimentConfig config;
  try {
    config = LoadConfig(options);
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return kMasterBadInput;
  }
  const fs::path run_dir(options.run_dir);
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec) {
    spdlog::error("cannot create the run dir {}: {}", run_dir.string(), ec.message());
    return kMasterBadInput;
  }
  if (fs::exists(run_dir / "summary.json")) {
    spdlog::error("{} already holds a finished run (summary.json); choose another --run-dir",
                  run_dir.string());
    return kMasterBadInput;
  }
  const std::string bind = options.bind.empty() ? DefaultBind(run_dir) : options.bind;
  if (!IsLoopbackOrIpc(bind)) {
    spdlog::warn("SERVING PLAIN TCP BEYOND LOOPBACK on {}: anyone who reaches this port can take "
                 "tasks and send results",
                 bind);
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto start = Clock::now();
  try {
    DispatchOptions dispatch;
    dispatch.bind = bind;
    dispatch.run_id = fmt::format("{}-{}", config.name, config.seed);
    dispatch.heartbeat = std::chrono::milliseconds(options.heartbeat_ms);
    dispatch.liveness = std::chrono::milliseconds(options.liveness_ms);
    Dispatcher dispatcher(dispatch, config.sim);
    {
      std::ofstream(run_dir / "master.endpoint") << dispatcher.endpoint() << "\n";
    }
    Dispatcher::LocalWorkerSpec local;
    local.log_level = options.log_level;
    dispatcher.StartLocalWorkers(options.workers, local);
    spdlog::info("experiment '{}': population {}, {} kept, {}-{} modules, up to {} generations, "
                 "seed {}",
                 config.name, config.population_size, config.KeptCount(), config.min_modules,
                 config.max_modules, config.stop.generations, config.seed);

    Progress progress(isatty(STDERR_FILENO) != 0, config.stop.generations,
                      config.population_size, config.KeptCount());
    int generation = 0;
    dispatcher.set_progress([&](const DispatchProgress& p) { progress.Update(generation, p); });
    auto generation_start = Clock::now();
    EvolutionOptions evolution;
    evolution.on_generation = [&](const Population& ranked, const GenerationStats& stats) {
      const auto now = Clock::now();
      progress.GenerationDone(stats, dispatcher.totals(),
                              std::chrono::duration<double>(now - generation_start).count());
      generation_start = now;
      generation = ranked.generation + 1;
      dispatcher.set_generation(generation);
      return true;
    };

    EvolutionOutcome outcome;
    try {
      outcome = RunEvolution(config, dispatcher, evolution);
    } catch (const Dispatcher::Interrupted&) {
      progress.Clear();
      spdlog::warn("interrupted during generation {}: stopping the workers", generation);
      dispatcher.Shutdown("the master was interrupted");
      return kMasterInterrupted;
    }
    dispatcher.Shutdown("the run is complete");
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const nlohmann::json summary = SummaryJson(config, outcome, dispatcher.totals(), wall);
    WriteJsonFile((run_dir / "summary.json").string(), summary);
    // The best creature as a genome file that molecube-sim reads.
    WriteJsonFile((run_dir / "best.json").string(), summary["best_genome"]);
    spdlog::info("done after {} generation(s) ({}), {:.1f} s: best fitness {} ({} modules), "
                 "population digest {}",
                 summary["generations"].get<int>(), StopReasonName(outcome.reason), wall,
                 summary["best_fitness"].get<double>(), summary["best_modules"].get<int>(),
                 summary["population_digest"].get<std::string>());
    const DispatchTotals totals = dispatcher.totals();
    spdlog::info("{} simulations, {} requeued task(s), {} dropped late result(s), {} dropped bad "
                 "message(s), {} worker(s) lost",
                 totals.simulations, totals.scheduler.requeued, totals.scheduler.duplicates,
                 totals.transport.bad_messages, totals.scheduler.workers_lost);
    spdlog::info("results: {}", (run_dir / "summary.json").string());
    return kMasterOk;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kMasterFailed;
  }
}

}  // namespace molecube
