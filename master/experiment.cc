#include "master/experiment.h"

#include <chrono>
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
#include "master/dashboard/dashboard_urls.h"
#include "master/dispatch/worker_pool.h"
#include "master/dispatch/zap_handler.h"
#include "master/evolution/experiment_config.h"
#include "master/evolution/search.h"
#include "master/process_host.h"
#include "master/progress.h"
#include "master/run_dir_lock.h"
#include "master/run_session.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

// One master process's run, in the order of its steps, over a process
// host (process_host.h). Run() returns the exit code; each step throws
// InputError or StoreError for what the user must fix (exit 2), Interrupted
// for a stop request (130), anything else for what went wrong (exit 1).
class MasterRun {
 public:
  explicit MasterRun(const MasterOptions& options)
      : options_(options), run_dir_(options.run_dir), host_(options, run_dir_) {}

  int Run() {
    const RunSource source{options_.config_path, options_.run_dir,     options_.resume,
                           options_.seed,        options_.generations, options_.population};
    try {
      CheckInput(source);
      LockAndSecure();
      run_.emplace(source, options_.hooks);
      if (run_->AlreadyComplete())
        return kMasterOk;
    } catch (...) {  // InputError, StoreError, a held lock: all of it input
      const int code = ExitCodeOf(std::current_exception(), kMasterBadInput);
      RemoveRunDirMadeHere();
      return code;
    }
    host_.HandleSignals();
    session_start_ = Steady::now();
    try {
      StartService();
      StartDashboard();
      LogExperiment(run_->config());
      const EvolutionOutcome outcome = Evolve();
      host_.pool()->Shutdown("the run is complete");
      Finish(outcome);
      PublishEnd("finished");
      return kMasterOk;
    } catch (...) {
      return End(std::current_exception());
    }
  }

 private:
  // A session that stopped early: interrupted (what is saved stays saved),
  // or failed.
  int End(const std::exception_ptr& failure) {
    const int code = ExitCodeOf(failure);
    if (code != kMasterInterrupted) {
      if (host_.pool())
        host_.pool()->Shutdown("the master failed");
      PublishEnd("failed");
      return code;
    }
    if (progress_)
      progress_->Clear();
    spdlog::warn(
        "interrupted during generation {}; every completed generation is saved: continue with "
        "--resume",
        run_->generation());
    if (host_.pool())
      host_.pool()->Shutdown("the master was interrupted");
    PublishEnd("interrupted");
    return code;
  }

  // Every input that can be checked without writing anything: the config
  // (a new run's), --http and the socket's security flags. A refused
  // command leaves no run dir behind.
  void CheckInput(const RunSource& source) {
    host_.CheckFlags();
    if (!options_.resume)
      (void)LoadRunConfig(source);
  }

  // What setup refused after it had made the run dir (a store it cannot
  // create): the dir goes again, if this process made it and holds its
  // lock. Without the lock another master may have taken the new dir.
  void RemoveRunDirMadeHere() {
    if (!made_run_dir_ || !host_.locked())
      return;
    run_.reset();
    std::error_code ec;
    fs::remove_all(run_dir_, ec);
  }

  // The run dir's lock first (one master per run dir), then the socket's
  // security: a refused setup must leave no run behind.
  void LockAndSecure() {
    if (!options_.resume) {
      std::error_code ec;
      if (run_dir_.has_parent_path())
        fs::create_directories(run_dir_.parent_path(), ec);
      made_run_dir_ = !ec && fs::create_directory(run_dir_, ec);  // made by this process's mkdir
      if (!ec)
        fs::create_directories(run_dir_, ec);
      if (ec)
        throw InputError(
            fmt::format("cannot create the run dir {}: {}", options_.run_dir, ec.message()));
    }
    // A missing run dir to resume is RunSession's to report.
    if (fs::is_directory(run_dir_))
      host_.Lock();
    host_.Secure();
  }

  // The socket, the worker pool, the run's slot in it and the local workers.
  void StartService() {
    run_->Attach(host_.StartPool(run_->run_id(), run_->config().sim), 0);
    host_.StartLocalWorkers();
  }

  // The search on a thread of its own, through the run's queue, while this
  // thread drives the pool's loop (ServeWhile), as a campaign's runs do.
  EvolutionOutcome Evolve() {
    const EvolutionOptions settings = EvolutionSettings();
    EvolutionOutcome outcome;
    ServeWhile(*host_.pool(), [&] {
      outcome = RunSearch(run_->config(), run_->queue(), settings);
    });
    return outcome;
  }

  // --http: the dashboard over this run dir, with the live figures
  // (docs/dashboard.md). Its URL goes to the log and to RUN_DIR/dashboard.url.
  void StartDashboard() {
    DashboardOptions dashboard;
    dashboard.run_dirs = {run_dir_.string()};
    dashboard.live = {&live_};
    host_.StartDashboard(std::move(dashboard), run_dir_ / "dashboard.url");
  }

  // The dashboard's live figures, from the pool's progress (its loop's
  // thread; a copy under a mutex, so the loop never waits on a reader).
  void PublishProgress(const DispatchProgress& p) {
    if (!host_.has_dashboard())
      return;
    LiveSnapshot snapshot;
    snapshot.state = "running";
    snapshot.generation = run_->generation();
    snapshot.done = p.done;
    snapshot.total = p.total;
    snapshot.per_second = p.per_second;
    snapshot.workers = p.workers;
    snapshot.worker_rows = host_.pool()->worker_rows();
    const int left = run_->config().stop.generations - run_->generation() - 1;  // after this one
    if (p.per_second > 0 && left >= 0)
      snapshot.eta_seconds =
          (p.total - p.done + static_cast<double>(left) * p.total) / p.per_second;
    live_.Publish(std::move(snapshot));
  }

  void PublishEnd(const std::string& state) {
    if (!host_.has_dashboard())
      return;
    LiveSnapshot snapshot = live_.Get();
    snapshot.state = state;
    snapshot.eta_seconds = state == "finished" ? 0 : -1;
    if (host_.pool())
      snapshot.worker_rows = host_.pool()->worker_rows();
    live_.Publish(std::move(snapshot));
    host_.StopDashboard();
  }

  EvolutionOptions EvolutionSettings() {
    const ExperimentConfig& config = run_->config();
    progress_ = std::make_unique<Progress>(isatty(STDERR_FILENO) != 0, config.stop.generations,
                                           config.population_size, config.KeptCount(),
                                           config.sim.trials.count);
    host_.pool()->set_progress([this](const DispatchProgress& p) {
      progress_->Update(run_->generation(), p);
      PublishProgress(p);
    });
    return run_->Settings(
        options_.verify_elites, [this](const GenerationStats& stats, const GenerationRecord& record,
                                       const DispatchTotals& t) {
          progress_->GenerationDone(stats, t, record.wall_seconds);
          if (host_.has_dashboard()) {  // the stored generation, to the page (the rate stays)
            LiveSnapshot snapshot = live_.Get();
            snapshot.generation = run_->generation();
            snapshot.done = 0;
            snapshot.workers = host_.pool()->workers();
            snapshot.worker_rows = host_.pool()->worker_rows();
            live_.Publish(std::move(snapshot));
          }
        });
  }

  void Finish(const EvolutionOutcome& outcome) {
    const double wall = std::chrono::duration<double>(Steady::now() - session_start_).count();
    run_->Finish(outcome, wall);
    const DispatchTotals totals = run_->queue().totals();
    spdlog::info(
        "this session: {} simulations, {} requeued task(s), {} dropped late result(s), "
        "{} dropped bad message(s), {} worker(s) lost, {} refused for other physics, {:.1f} s",
        totals.simulations, totals.scheduler.requeued, totals.scheduler.duplicates,
        totals.transport.bad_messages, totals.scheduler.workers_lost, totals.other_physics_refused,
        wall);
    spdlog::info("results: {} (run.db, summary.json, best.json)", run_dir_.string());
  }

  const MasterOptions& options_;
  const fs::path run_dir_;
  bool made_run_dir_ = false;  // the run dir did not exist before this process
  std::optional<RunSession> run_;
  std::unique_ptr<Progress> progress_;
  LiveStatus live_;   // before the host: its dashboard reads it
  ProcessHost host_;  // after the run: its pool is gone before the run's queue
  Steady::time_point session_start_;
};

}  // namespace

void LogExperiment(const ExperimentConfig& config) {
  if (const std::string about = AlgorithmOf(config).Describe(config); !about.empty())
    spdlog::info("{}", about);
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
