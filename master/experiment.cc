#include "master/experiment.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <unordered_map>
#include <iostream>

#include <fmt/format.h>
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include "common/curve_keys.h"
#include "common/hash.h"
#include "common/text_format.h"
#include "master/dispatch/zap_handler.h"
#include "master/dispatch/dispatcher.h"
#include "master/dispatch/zmq_transport.h"
#include "master/evolution/evolution.h"
#include "master/evolution/experiment_config.h"
#include "master/progress.h"
#include "master/run_dir_lock.h"
#include "master/store/run_store.h"
#include "master/summary.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

void OnSignal(int) { Dispatcher::RequestStop(); }

void ApplyOverrides(const MasterOptions& options, ExperimentConfig* config) {
  if (options.seed) config->seed = *options.seed;
  if (options.generations) config->stop.generations = *options.generations;
  if (options.population) config->population_size = *options.population;
}

ExperimentConfig LoadConfig(const MasterOptions& options) {
  ExperimentConfig config = LoadExperimentConfigFile(options.config_path);
  ApplyOverrides(options, &config);
  // The trials draw from the run's seed unless the config names their own;
  // stored resolved, so a creature file made from the run carries it.
  if (config.sim.trials.seed == 0) config.sim.trials.seed = config.seed;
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
    // RunMaster has made the run dir already (the CURVE keys go there first).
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

// The CURVE setup of the master's socket, by the rules of MasterOptions.
// Throws InputError with what to do instead.
std::optional<CurveServerConfig> CurveFor(const MasterOptions& options, const std::string& bind,
                                          const fs::path& run_dir) {
  const bool beyond_loopback = !IsLoopbackOrIpc(bind);
  const bool asked = !options.curve_secret_path.empty() || !options.allow_keys_path.empty();
  if (!asked && (!beyond_loopback || options.insecure)) {
    if (beyond_loopback) {
      spdlog::warn("SERVING PLAIN TCP BEYOND LOOPBACK on {} (--insecure): anyone who reaches this "
                   "port can take tasks and send results",
                   bind);
    }
    return std::nullopt;
  }
  if (options.insecure) throw InputError("--insecure contradicts --curve-secret and --allow-keys");
  if (options.allow_keys_path.empty()) {
    throw InputError(fmt::format(
        "{} is beyond loopback, so CURVE is on: give --allow-keys FILE|DIR with the workers' public "
        "keys (molecube-master keygen NAME makes a key pair), or --insecure to serve plain TCP",
        bind));
  }
  CurveServerConfig curve;
  curve.allowed_worker_keys = ReadAllowedKeys(options.allow_keys_path);
  std::string secret = options.curve_secret_path;
  if (secret.empty()) {
    secret = (run_dir / "master.secret").string();
    if (!fs::exists(secret)) {
      WriteKeyFiles((run_dir / "master").string(), NewCurveKeyPair());
      spdlog::info("made the master's key pair {}; workers need {}", secret,
                   (run_dir / "master.public").string());
    }
  }
  curve.master = ReadSecretKeyFile(secret);
  // Workers find the master's public key in the run dir.
  const fs::path master_public = run_dir / "master.public";
  if (!fs::exists(master_public) || ReadPublicKeyFile(master_public.string()) != curve.master.public_key) {
    std::ofstream(master_public) << "# molecube CURVE public key of the master\npublic-key = \""
                                 << curve.master.public_key << "\"\n";
  }
  if (options.workers > 0) {
    // Local workers need a key the master admits: their own, made here.
    const std::string local = (run_dir / "local-worker").string();
    if (!fs::exists(local + ".secret")) WriteKeyFiles(local, NewCurveKeyPair());
    curve.allowed_worker_keys.push_back(ReadSecretKeyFile(local + ".secret").public_key);
  }
  return curve;
}

double TotalWall(const std::vector<GenerationRecord>& history) {
  double total = 0;
  for (const GenerationRecord& r : history) total += r.wall_seconds;
  return total;
}

}  // namespace

int RunMaster(const MasterOptions& options) {
  const fs::path run_dir(options.run_dir);
  const std::string bind = options.bind.empty() ? DefaultBind(run_dir) : options.bind;
  // The run dir's lock first (one master per run dir), then the socket's
  // security: a refused setup must leave no run behind.
  std::optional<RunDirLock> lock;
  std::optional<CurveServerConfig> curve;
  try {
    if (!options.resume) {
      std::error_code ec;
      fs::create_directories(run_dir, ec);
      if (ec) throw InputError(fmt::format("cannot create the run dir {}: {}", options.run_dir, ec.message()));
    }
    // A missing run dir to resume is OpenRun's to report.
    if (fs::is_directory(run_dir)) lock.emplace(options.run_dir);
    curve = CurveFor(options, bind, run_dir);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kMasterBadInput;
  }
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

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto start = Steady::now();
  try {
    DispatchOptions dispatch;
    dispatch.run_id = run.store->run_id();
    dispatch.heartbeat = std::chrono::milliseconds(options.heartbeat_ms);
    dispatch.liveness = std::chrono::milliseconds(options.liveness_ms);
    dispatch.verify_elites = options.verify_elites;
    if (curve) curve->fail_after_requests = options.hooks.zap_fail_after;
    run.store->set_checkpoint_hook(options.hooks.inside_checkpoint);
    auto transport = std::make_unique<ZmqTransport>(bind, curve);
    spdlog::info("master listening on {}{}", transport->endpoint(),
                 curve ? fmt::format(" (CURVE, {} allowed worker key(s))", curve->allowed_worker_keys.size())
                       : "");
    const SteadyClock clock;
    Dispatcher dispatcher(dispatch, config.sim, std::move(transport), clock);
    {
      std::ofstream(run_dir / "master.endpoint") << dispatcher.endpoint() << "\n";
    }
    Dispatcher::LocalWorkerSpec local;
    local.log_level = options.log_level;
    if (curve && options.workers > 0) {
      local.extra_arguments = {"--curve-secret", (run_dir / "local-worker.secret").string(),
                               "--master-key", (run_dir / "master.public").string()};
    }
    dispatcher.StartLocalWorkers(options.workers, local);
    spdlog::info("experiment '{}': population {}, {} kept, {}-{} modules, up to {} generations, "
                 "seed {}, {}",
                 config.name, config.population_size, config.KeptCount(), config.min_modules,
                 config.max_modules, config.stop.generations, config.seed,
                 config.sim.trials.count == 1
                     ? std::string("one trial per evaluation")
                     : fmt::format("{} trials per evaluation ({} of their fitness)",
                                   config.sim.trials.count, AggregateName(config.sim.trials.aggregate)));

    Progress progress(isatty(STDERR_FILENO) != 0, config.stop.generations,
                      config.population_size, config.KeptCount(), config.sim.trials.count);
    int generation = run.resume_from ? run.resume_from->generation + 1 : 0;
    dispatcher.set_generation(generation);
    dispatcher.set_result_sink([&](const std::vector<Dispatcher::TrialResult>& fresh) {
      std::vector<TrialRecord> records;
      for (const Dispatcher::TrialResult& r : fresh) records.push_back({r.genome, r.trial, &r.result});
      run.store->SaveResults(records);
      spdlog::debug("saved {} trial result(s) of generation {}", fresh.size(), generation);
      if (options.hooks.results_saved) options.hooks.results_saved(generation);
    });
    // Trial results the previous master saved before it stopped mid-generation.
    SavedTrials saved;
    if (run.resume_from) {
      for (SavedTrialResult& r : run.store->SavedResults()) saved.Add(r.genome, r.trial, std::move(r.result));
      if (saved.size() > 0) {
        spdlog::info("{} trial result(s) saved before the interruption will be reused", saved.size());
      }
    }
    dispatcher.set_saved_trials(&saved);
    dispatcher.set_progress([&](const DispatchProgress& p) { progress.Update(generation, p); });
    auto generation_start = Steady::now();
    DispatchTotals before = dispatcher.totals();
    EvolutionOptions evolution;
    evolution.resume_from = run.resume_from;
    evolution.elapsed_before_s = TotalWall(run.history);
    evolution.verify_kept = options.verify_elites;
    evolution.on_generation = [&](const Population& ranked, const GenerationStats& stats) {
      const auto now = Steady::now();
      const DispatchTotals totals = dispatcher.totals();
      GenerationRecord record;
      record.stats = stats;
      record.wall_seconds = std::chrono::duration<double>(now - generation_start).count();
      record.simulations = totals.simulations - before.simulations;
      record.requeued = totals.scheduler.requeued - before.scheduler.requeued;
      record.workers = dispatcher.workers();
      for (const Dispatcher::SuspectEvent& e : dispatcher.TakeSuspectEvents()) {
        run.store->RecordSuspect(ranked.generation, e.worker_id, e.detail);
      }
      spdlog::debug("checkpoint: writing generation {}", ranked.generation);
      run.store->SaveGeneration(ranked, record);  // the checkpoint
      if (options.hooks.checkpoint_done) options.hooks.checkpoint_done(ranked.generation);
      run.history.push_back(record);
      progress.GenerationDone(stats, totals, record.wall_seconds);
      before = totals;
      generation_start = Steady::now();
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
    const double wall = std::chrono::duration<double>(Steady::now() - start).count();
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

int RunKeygen(const std::string& prefix) {
  try {
    WriteKeyFiles(prefix, NewCurveKeyPair());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kMasterBadInput;
  }
  std::cout << fmt::format("wrote {0}.secret (keep it private) and {0}.public\n", prefix);
  return kMasterOk;
}

}  // namespace molecube
