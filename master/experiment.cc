#include "master/experiment.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <unordered_map>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/curve_keys.h"
#include "common/hash.h"
#include "common/run_program.h"
#include "common/text_format.h"
#include "master/dashboard/dashboard_server.h"
#include "master/dispatch/dispatcher.h"
#include "master/dispatch/zap_handler.h"
#include "master/dispatch/zmq_transport.h"
#include "master/evolution/experiment_config.h"
#include "master/evolution/search.h"
#include "master/progress.h"
#include "master/run_dir_lock.h"
#include "master/store/run_store.h"
#include "master/summary.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

void OnSignal(int) {
  Dispatcher::RequestStop();
}

void ApplyOverrides(const MasterOptions& options, ExperimentConfig* config) {
  if (options.seed)
    config->seed = *options.seed;
  if (options.generations)
    config->stop.generations = *options.generations;
  if (options.population)
    config->population_size = *options.population;
}

ExperimentConfig LoadConfig(const MasterOptions& options) {
  ExperimentConfig config = LoadExperimentConfigFile(options.config_path);
  ApplyOverrides(options, &config);
  // The trials draw from the run's seed unless the config names their own;
  // stored resolved, so a creature file made from the run carries it.
  if (config.sim.trials.seed == 0)
    config.sim.trials.seed = config.seed;
  if (std::string error = ExperimentConfigError(config); !error.empty()) {
    throw InputError(
        fmt::format("{} with the command-line overrides: {}", options.config_path, error));
  }
  return config;
}

// ipc in the run dir for a local run (no port to pick, nothing exposed);
// loopback tcp when the path is too long for a unix socket.
std::string DefaultBind(const fs::path& run_dir) {
  const std::string path = fs::absolute(run_dir / "master.ipc").string();
  if (path.size() < 100)
    return "ipc://" + path;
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
      throw InputError(
          fmt::format("cannot resume {}: the config differs from the stored one (only "
                      "the stop criteria may change): {}",
                      options.run_dir, conflict));
    }
  } else {
    ApplyOverrides(options, &start.config);
    if (std::string conflict = ResumeConflict(stored, start.config); !conflict.empty()) {
      throw InputError(
          fmt::format("cannot resume {} with these flags: {}", options.run_dir, conflict));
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
      spdlog::warn(
          "SERVING PLAIN TCP BEYOND LOOPBACK on {} (--insecure): anyone who reaches this "
          "port can take tasks and send results",
          bind);
    }
    return std::nullopt;
  }
  if (options.insecure)
    throw InputError("--insecure contradicts --curve-secret and --allow-keys");
  if (options.allow_keys_path.empty()) {
    throw InputError(fmt::format(
        "{} is beyond loopback, so CURVE is on: give --allow-keys FILE|DIR with the workers' "
        "public "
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
  if (!fs::exists(master_public) ||
      ReadPublicKeyFile(master_public.string()) != curve.master.public_key) {
    std::ofstream(master_public) << "# molecube CURVE public key of the master\npublic-key = \""
                                 << curve.master.public_key << "\"\n";
  }
  if (options.workers > 0) {
    // Local workers need a key the master admits: their own, made here.
    const std::string local = (run_dir / "local-worker").string();
    if (!fs::exists(local + ".secret"))
      WriteKeyFiles(local, NewCurveKeyPair());
    curve.allowed_worker_keys.push_back(ReadSecretKeyFile(local + ".secret").public_key);
  }
  return curve;
}

double TotalWall(const std::vector<GenerationRecord>& history) {
  double total = 0;
  for (const GenerationRecord& r : history)
    total += r.wall_seconds;
  return total;
}

// One master process's run, in the order of its steps. Run() returns the
// exit code; each step throws InputError or StoreError for what the user
// must fix (exit 2), anything else for what went wrong (exit 1).
class MasterRun {
 public:
  explicit MasterRun(const MasterOptions& options)
      : options_(options),
        run_dir_(options.run_dir),
        bind_(options.bind.empty() ? DefaultBind(run_dir_) : options.bind) {}

  int Run() {
    try {
      LockAndSecure();
      run_ = OpenRun(options_);
      if (options_.verify_elites && run_.config.algorithm == Algorithm::kMapElites) {
        throw InputError(
            "--verify-elites verifies the GA's kept set; it does not work with "
            "algorithm MAP_ELITES yet");
      }
    } catch (const std::exception& e) {  // InputError, StoreError, a held lock
      spdlog::error("{}", e.what());
      return kMasterBadInput;
    }
    if (AlreadyComplete())
      return kMasterOk;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    session_start_ = Steady::now();
    try {
      StartService();
      KeepResults();
      CheckPhysics();
      StartDashboard();
      LogExperiment();
      EvolutionOutcome outcome;
      try {
        outcome = RunSearch(run_.config, *dispatcher_, EvolutionSettings());
      } catch (const Dispatcher::Interrupted&) {
        progress_->Clear();
        spdlog::warn(
            "interrupted during generation {}; every completed generation is saved: "
            "continue with --resume",
            generation_);
        dispatcher_->Shutdown("the master was interrupted");
        PublishEnd("interrupted");
        return kMasterInterrupted;
      }
      dispatcher_->Shutdown("the run is complete");
      Finish(outcome);
      PublishEnd("finished");
      return kMasterOk;
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      PublishEnd("failed");
      return kMasterFailed;
    }
  }

 private:
  // The run dir's lock first (one master per run dir), then the socket's
  // security: a refused setup must leave no run behind.
  void LockAndSecure() {
    // A bad --http is refused before anything is made.
    if (!options_.http.empty()) {
      http_ = ParseHttpAddress(options_.http);
      CheckHttpAddress(*http_, options_.http_remote);
    }
    if (!options_.resume) {
      std::error_code ec;
      fs::create_directories(run_dir_, ec);
      if (ec)
        throw InputError(
            fmt::format("cannot create the run dir {}: {}", options_.run_dir, ec.message()));
    }
    // A missing run dir to resume is OpenRun's to report.
    if (fs::is_directory(run_dir_))
      lock_.emplace(options_.run_dir);
    curve_ = CurveFor(options_, bind_, run_dir_);
    if (curve_)
      curve_->fail_after_requests = options_.hooks.zap_fail_after;
  }

  // A resumed run that has met its stop criteria: the summary again, no work.
  bool AlreadyComplete() {
    if (!run_.resume_from)
      return false;
    const GenerationRecord& last = run_.history.back();
    const StopReason done = CheckStop(run_.config, last.stats, TotalWall(run_.history));
    if (done == StopReason::kNotYet) {
      spdlog::info("resuming {} after generation {}", options_.run_dir, last.stats.generation);
      return false;
    }
    spdlog::info("{}: the run is already complete (generation {}, stop: {}); nothing to do",
                 options_.run_dir, last.stats.generation, StopReasonName(done));
    EvolutionOutcome outcome{*run_.resume_from, last.stats, done, std::nullopt};
    if (run_.config.algorithm == Algorithm::kMapElites) {
      const Archive archive = ReplayArchive(run_.config, last.stats.generation, LoadBatch());
      if (!archive.Occupied().empty())
        outcome.final_ranked = RankedElites(archive, last.stats.generation);
      outcome.archive = FiguresOf(archive, run_.config);
    }
    WriteSummary(run_dir_.string(), run_.config, outcome, run_.history, DispatchTotals{}, 0.0,
                 run_.store->OtherPhysicsWorkers());
    return true;
  }

  // The socket, the dispatcher and the local workers.
  void StartService() {
    DispatchOptions dispatch;
    dispatch.run_id = run_.store->run_id();
    dispatch.heartbeat = std::chrono::milliseconds(options_.heartbeat_ms);
    dispatch.liveness = std::chrono::milliseconds(options_.liveness_ms);
    dispatch.verify_elites = options_.verify_elites;
    dispatch.accept_any_physics = options_.accept_any_physics;
    run_.store->set_checkpoint_hook(options_.hooks.inside_checkpoint);
    auto transport = std::make_unique<ZmqTransport>(bind_, curve_);
    spdlog::info("master listening on {}{}", transport->endpoint(),
                 curve_ ? fmt::format(" (CURVE, {} allowed worker key(s))",
                                      curve_->allowed_worker_keys.size())
                        : "");
    dispatcher_ =
        std::make_unique<Dispatcher>(dispatch, run_.config.sim, std::move(transport), clock_);
    std::ofstream(run_dir_ / "master.endpoint") << dispatcher_->endpoint() << "\n";
    Dispatcher::LocalWorkerSpec local;
    local.log_level = options_.log_level;
    if (curve_ && options_.workers > 0) {
      local.extra_arguments = {"--curve-secret", (run_dir_ / "local-worker.secret").string(),
                               "--master-key", (run_dir_ / "master.public").string()};
    }
    dispatcher_->StartLocalWorkers(options_.workers, local);
  }

  // Trial results go to the run store as they arrive, and those the previous
  // master saved before it stopped mid-generation are reused.
  void KeepResults() {
    generation_ = run_.resume_from ? run_.resume_from->generation + 1 : 0;
    dispatcher_->set_generation(generation_);
    dispatcher_->set_result_sink([this](const std::vector<Dispatcher::TrialResult>& fresh) {
      std::vector<TrialRecord> records;
      for (const Dispatcher::TrialResult& r : fresh)
        records.push_back({r.genome, r.trial, &r.result});
      run_.store->SaveResults(records);
      spdlog::debug("saved {} trial result(s) of generation {}", fresh.size(), generation_);
      if (options_.hooks.results_saved)
        options_.hooks.results_saved(generation_);
    });
    if (run_.resume_from) {
      for (SavedTrialResult& r : run_.store->SavedResults())
        saved_.Add(r.genome, r.trial, std::move(r.result));
      if (saved_.size() > 0) {
        spdlog::info("{} trial result(s) saved before the interruption will be reused",
                     saved_.size());
      }
    }
    dispatcher_->set_saved_trials(&saved_);
  }

  // Workers must simulate the run's physics bit for bit: the stored
  // reference, or the first worker's, kept for later sessions.
  void CheckPhysics() {
    std::vector<SavedTrialResult> stored = run_.store->PhysicsReference();
    if (!stored.empty()) {
      PhysicsReference reference;
      for (SavedTrialResult& s : stored) {
        reference.items.push_back({std::move(s.genome), s.trial});
        reference.results.push_back(std::move(s.result));
      }
      dispatcher_->set_physics_reference(std::move(reference));
    }
    dispatcher_->set_physics_reference_sink([this](const PhysicsReference& reference) {
      std::vector<TrialRecord> records;
      for (size_t i = 0; i < reference.items.size(); ++i) {
        records.push_back(
            {&reference.items[i].genome, reference.items[i].trial, &reference.results[i]});
      }
      run_.store->SavePhysicsReference(records);
    });
    dispatcher_->set_other_physics_sink(
        [this](const std::string& worker, const std::string& detail) {
          run_.store->RecordOtherPhysics(worker, detail);
        });
  }

  // --http: the dashboard over this run dir, with the live figures
  // (docs/dashboard.md). Its URL goes to the log and to RUN_DIR/dashboard.url.
  void StartDashboard() {
    if (!http_)
      return;
    DashboardOptions dashboard;
    dashboard.address = *http_;
    dashboard.allow_remote = options_.http_remote;
    dashboard.run_dirs = {run_dir_.string()};
    dashboard.live = &live_;
    dashboard.sim_executable = SiblingExecutable("molecube-sim");
    dashboard_ = std::make_unique<DashboardServer>(std::move(dashboard));
    dashboard_->Start();
    std::ofstream(run_dir_ / "dashboard.url") << dashboard_->url() << "\n";
    spdlog::info("dashboard: {}", dashboard_->url());
  }

  // The dashboard's live figures, from the dispatcher's progress (its
  // thread; a copy under a mutex, so the loop never waits on a reader).
  void PublishProgress(const DispatchProgress& p) {
    if (!dashboard_)
      return;
    LiveSnapshot snapshot;
    snapshot.state = "running";
    snapshot.generation = generation_;
    snapshot.done = p.done;
    snapshot.total = p.total;
    snapshot.per_second = p.per_second;
    snapshot.workers = p.workers;
    snapshot.worker_rows = dispatcher_->worker_rows();
    const int left = run_.config.stop.generations - generation_ - 1;  // after this one
    if (p.per_second > 0 && left >= 0)
      snapshot.eta_seconds =
          (p.total - p.done + static_cast<double>(left) * p.total) / p.per_second;
    live_.Publish(std::move(snapshot));
  }

  void PublishEnd(const std::string& state) {
    if (!dashboard_)
      return;
    LiveSnapshot snapshot = live_.Get();
    snapshot.state = state;
    snapshot.eta_seconds = state == "finished" ? 0 : -1;
    snapshot.worker_rows = dispatcher_ ? dispatcher_->worker_rows() : snapshot.worker_rows;
    live_.Publish(std::move(snapshot));
    dashboard_->Stop();
  }

  void LogExperiment() const {
    const ExperimentConfig& config = run_.config;
    if (config.algorithm == Algorithm::kMapElites) {
      std::vector<std::string> axes;
      for (const ArchiveAxis& a : config.map_elites.axes) {
        axes.push_back(fmt::format("{} ({} bins over [{}, {}])", DescriptorName(a.descriptor),
                                   a.bins, a.min, a.max));
      }
      spdlog::info("MAP-Elites: batches of {} bred from an archive over {}", config.population_size,
                   fmt::join(axes, " x "));
    }
    spdlog::info(
        "experiment '{}': population {}, {} kept, {}-{} modules, up to {} generations, "
        "seed {}, {}",
        config.name, config.population_size, config.KeptCount(), config.min_modules,
        config.max_modules, config.stop.generations, config.seed,
        config.sim.trials.count == 1
            ? std::string("one trial per evaluation")
            : fmt::format("{} trials per evaluation ({} of their fitness)", config.sim.trials.count,
                          AggregateName(config.sim.trials.aggregate)));
  }

  EvolutionOptions EvolutionSettings() {
    const ExperimentConfig& config = run_.config;
    progress_ = std::make_unique<Progress>(isatty(STDERR_FILENO) != 0, config.stop.generations,
                                           config.population_size, config.KeptCount(),
                                           config.sim.trials.count);
    dispatcher_->set_progress([this](const DispatchProgress& p) {
      progress_->Update(generation_, p);
      PublishProgress(p);
    });
    generation_start_ = Steady::now();
    before_ = dispatcher_->totals();
    EvolutionOptions evolution;
    evolution.resume_from = run_.resume_from;
    evolution.elapsed_before_s = TotalWall(run_.history);
    evolution.verify_kept = options_.verify_elites;
    evolution.load_generation = LoadBatch();
    evolution.on_generation = [this](const Population& ranked, const GenerationStats& stats) {
      Checkpoint(ranked, stats);
      return true;
    };
    return evolution;
  }

  std::function<Population(int)> LoadBatch() const {
    return [store = run_.store.get()](int generation) {
      return store->LoadGeneration(generation);
    };
  }

  // After every generation: its record and the ranked population into
  // run.db, in one transaction.
  void Checkpoint(const Population& ranked, const GenerationStats& stats) {
    const DispatchTotals totals = dispatcher_->totals();
    GenerationRecord record;
    record.stats = stats;
    record.wall_seconds = std::chrono::duration<double>(Steady::now() - generation_start_).count();
    record.simulations = totals.simulations - before_.simulations;
    record.requeued = totals.scheduler.requeued - before_.scheduler.requeued;
    record.workers = dispatcher_->workers();
    for (const Dispatcher::SuspectEvent& e : dispatcher_->TakeSuspectEvents()) {
      run_.store->RecordSuspect(ranked.generation, e.worker_id, e.detail);
    }
    spdlog::debug("checkpoint: writing generation {}", ranked.generation);
    run_.store->SaveGeneration(ranked, record);
    if (options_.hooks.checkpoint_done)
      options_.hooks.checkpoint_done(ranked.generation);
    run_.history.push_back(record);
    progress_->GenerationDone(stats, totals, record.wall_seconds);
    before_ = totals;
    generation_start_ = Steady::now();
    generation_ = ranked.generation + 1;
    dispatcher_->set_generation(generation_);
    if (dashboard_) {  // the stored generation, to the page (the rate stays the last one)
      LiveSnapshot snapshot = live_.Get();
      snapshot.generation = generation_;
      snapshot.done = 0;
      snapshot.workers = dispatcher_->workers();
      snapshot.worker_rows = dispatcher_->worker_rows();
      live_.Publish(std::move(snapshot));
    }
  }

  void Finish(const EvolutionOutcome& outcome) {
    const double wall = std::chrono::duration<double>(Steady::now() - session_start_).count();
    const DispatchTotals totals = dispatcher_->totals();
    const std::vector<std::string> other_physics = run_.store->OtherPhysicsWorkers();
    const nlohmann::json summary = WriteSummary(run_dir_.string(), run_.config, outcome,
                                                run_.history, totals, wall, other_physics);
    spdlog::info(
        "done after {} generation(s) ({}): best fitness {} ({} modules), population "
        "digest {}",
        summary["generations"].get<int>(), StopReasonName(outcome.reason),
        summary["best_fitness"].get<double>(), summary["best_modules"].get<int>(),
        summary["population_digest"].get<std::string>());
    spdlog::info(
        "this session: {} simulations, {} requeued task(s), {} dropped late result(s), "
        "{} dropped bad message(s), {} worker(s) lost, {} refused for other physics, {:.1f} s",
        totals.simulations, totals.scheduler.requeued, totals.scheduler.duplicates,
        totals.transport.bad_messages, totals.scheduler.workers_lost, totals.other_physics_refused,
        wall);
    if (!other_physics.empty()) {
      spdlog::warn(
          "this run is NOT REPRODUCIBLE: {} worker(s) with other physics were admitted "
          "(--accept-any-physics)",
          other_physics.size());
    }
    spdlog::info("results: {} (run.db, summary.json, best.json)", run_dir_.string());
  }

  const MasterOptions& options_;
  const fs::path run_dir_;
  const std::string bind_;
  std::optional<RunDirLock> lock_;
  std::optional<CurveServerConfig> curve_;
  std::optional<HttpAddress> http_;  // --http, checked with the other input
  Start run_;
  const SteadyClock clock_;  // before the dispatcher, which holds it
  std::unique_ptr<Dispatcher> dispatcher_;
  std::unique_ptr<Progress> progress_;
  LiveStatus live_;
  std::unique_ptr<DashboardServer> dashboard_;  // after live_: stopped before it goes
  SavedTrials saved_;
  int generation_ = 0;
  Steady::time_point session_start_;
  Steady::time_point generation_start_;
  DispatchTotals before_;
};

}  // namespace

int RunMaster(const MasterOptions& options) {
  return MasterRun(options).Run();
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
