#include "master/experiment.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include "common/text_format.h"
#include "master/dispatch/dispatcher.h"
#include "master/evolution/evolution.h"
#include "master/evolution/experiment_config.h"
#include "master/progress.h"
#include "master/store/run_store.h"
#include "master/summary.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void OnSignal(int) { Dispatcher::RequestStop(); }

void ApplyOverrides(const MasterOptions& options, ExperimentConfig* config) {
  if (options.seed) config->seed = *options.seed;
  if (options.generations) config->stop.generations = *options.generations;
  if (options.population) config->population_size = *options.population;
}

ExperimentConfig LoadConfig(const MasterOptions& options) {
  ExperimentConfig config = LoadExperimentConfigFile(options.config_path);
  ApplyOverrides(options, &config);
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

// Where a run starts: a new store, or the checkpoint of an existing one.
struct Start {
  std::unique_ptr<RunStore> store;
  ExperimentConfig config;
  std::optional<Population> resume_from;
  std::vector<GenerationRecord> history;
};

// Throws InputError (bad config, conflicting resume) or StoreError.
Start OpenRun(const MasterOptions& options) {
  Start start;
  if (!options.resume) {
    start.config = LoadConfig(options);
    std::error_code ec;
    fs::create_directories(options.run_dir, ec);
    if (ec) throw InputError(fmt::format("cannot create the run dir {}: {}", options.run_dir, ec.message()));
    start.store = RunStore::Create(options.run_dir, start.config,
                                   fmt::format("{}-{}", start.config.name, start.config.seed));
    return start;
  }
  start.store = RunStore::Open(options.run_dir, /*read_only=*/false);
  const ExperimentConfig& stored = start.store->config();
  start.config = stored;
  if (!options.config_path.empty()) {
    start.config = LoadConfig(options);
    if (std::string conflict = ResumeConflict(stored, start.config); !conflict.empty()) {
      throw InputError(fmt::format("cannot resume {}: the config differs from the stored one (only "
                                   "the stop criteria may change): {}",
                                   options.run_dir, conflict));
    }
  } else {
    ApplyOverrides(options, &start.config);
    if (std::string conflict = ResumeConflict(stored, start.config); !conflict.empty()) {
      throw InputError(fmt::format("cannot resume {} with these flags: {}", options.run_dir, conflict));
    }
  }
  start.store->UpdateStopCriteria(start.config);
  start.history = start.store->Generations();
  if (const std::optional<int> last = start.store->LastGeneration()) {
    start.resume_from = start.store->LoadGeneration(*last);
  }
  return start;
}

double TotalWall(const std::vector<GenerationRecord>& history) {
  double total = 0;
  for (const GenerationRecord& r : history) total += r.wall_seconds;
  return total;
}

}  // namespace

int RunMaster(const MasterOptions& options) {
  Start run;
  try {
    run = OpenRun(options);
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return kMasterBadInput;
  } catch (const StoreError& e) {
    spdlog::error("{}", e.what());
    return kMasterBadInput;
  }
  const ExperimentConfig& config = run.config;
  const fs::path run_dir(options.run_dir);

  if (run.resume_from) {
    const GenerationRecord& last = run.history.back();
    const StopReason done = CheckStop(config, last.stats, TotalWall(run.history));
    if (done != StopReason::kNotYet) {
      spdlog::info("{}: the run is already complete (generation {}, stop: {}); nothing to do",
                   options.run_dir, last.stats.generation, StopReasonName(done));
      EvolutionOutcome outcome{*run.resume_from, last.stats, done};
      WriteSummary(run_dir.string(), config, outcome, run.history, DispatchTotals{}, 0.0);
      return kMasterOk;
    }
    spdlog::info("resuming {} after generation {}", options.run_dir, last.stats.generation);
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
    dispatch.run_id = run.store->run_id();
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
    int generation = run.resume_from ? run.resume_from->generation + 1 : 0;
    dispatcher.set_generation(generation);
    dispatcher.set_progress([&](const DispatchProgress& p) { progress.Update(generation, p); });
    auto generation_start = Clock::now();
    DispatchTotals before = dispatcher.totals();
    EvolutionOptions evolution;
    evolution.resume_from = run.resume_from;
    evolution.elapsed_before_s = TotalWall(run.history);
    evolution.on_generation = [&](const Population& ranked, const GenerationStats& stats) {
      const auto now = Clock::now();
      const DispatchTotals totals = dispatcher.totals();
      GenerationRecord record;
      record.stats = stats;
      record.wall_seconds = std::chrono::duration<double>(now - generation_start).count();
      record.simulations = totals.simulations - before.simulations;
      record.requeued = totals.scheduler.requeued - before.scheduler.requeued;
      record.workers = dispatcher.workers();
      spdlog::debug("checkpoint: writing generation {}", ranked.generation);
      run.store->SaveGeneration(ranked, record);  // the checkpoint
      run.history.push_back(record);
      progress.GenerationDone(stats, totals, record.wall_seconds);
      before = totals;
      generation_start = Clock::now();
      generation = ranked.generation + 1;
      dispatcher.set_generation(generation);
      return true;
    };

    EvolutionOutcome outcome;
    try {
      outcome = RunEvolution(config, dispatcher, evolution);
    } catch (const Dispatcher::Interrupted&) {
      progress.Clear();
      spdlog::warn("interrupted during generation {}; every completed generation is saved: "
                   "continue with --resume",
                   generation);
      dispatcher.Shutdown("the master was interrupted");
      return kMasterInterrupted;
    }
    dispatcher.Shutdown("the run is complete");
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const DispatchTotals totals = dispatcher.totals();
    const nlohmann::json summary =
        WriteSummary(run_dir.string(), config, outcome, run.history, totals, wall);
    spdlog::info("done after {} generation(s) ({}): best fitness {} ({} modules), population "
                 "digest {}",
                 summary["generations"].get<int>(), StopReasonName(outcome.reason),
                 summary["best_fitness"].get<double>(), summary["best_modules"].get<int>(),
                 summary["population_digest"].get<std::string>());
    spdlog::info("this session: {} simulations, {} requeued task(s), {} dropped late result(s), "
                 "{} dropped bad message(s), {} worker(s) lost, {:.1f} s",
                 totals.simulations, totals.scheduler.requeued, totals.scheduler.duplicates,
                 totals.transport.bad_messages, totals.scheduler.workers_lost, wall);
    spdlog::info("results: {} (run.db, summary.json, best.json)", run_dir.string());
    return kMasterOk;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kMasterFailed;
  }
}

}  // namespace molecube
