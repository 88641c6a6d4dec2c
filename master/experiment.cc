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
#include "master/dispatch/dispatcher.h"
#include "master/dispatch/zap_handler.h"
#include "master/evolution/experiment_config.h"
#include "master/evolution/search.h"
#include "master/master_service.h"
#include "master/progress.h"
#include "master/run_dir_lock.h"
#include "master/run_session.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

// One master process's run, in the order of its steps. Run() returns the
// exit code; each step throws InputError or StoreError for what the user
// must fix (exit 2), anything else for what went wrong (exit 1).
class MasterRun {
 public:
  explicit MasterRun(const MasterOptions& options)
      : options_(options), run_dir_(options.run_dir), bind_(BindFor(options, run_dir_)) {}

  int Run() {
    const RunSource source{options_.config_path, options_.run_dir,     options_.resume,
                           options_.seed,        options_.generations, options_.population};
    try {
      CheckInput(source);
      LockAndSecure();
      run_.emplace(source, options_.hooks);
    } catch (const std::exception& e) {  // InputError, StoreError, a held lock
      spdlog::error("{}", e.what());
      RemoveRunDirMadeHere();
      return kMasterBadInput;
    }
    if (run_->AlreadyComplete())
      return kMasterOk;
    StopOnSignals(stop_);
    session_start_ = Steady::now();
    try {
      StartService();
      StartDashboard();
      LogExperiment(run_->config());
      EvolutionOutcome outcome;
      try {
        outcome = RunSearch(run_->config(), *dispatcher_, EvolutionSettings());
      } catch (const Dispatcher::Interrupted&) {
        progress_->Clear();
        spdlog::warn(
            "interrupted during generation {}; every completed generation is saved: "
            "continue with --resume",
            run_->generation());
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
  // Every input that can be checked without writing anything: the config
  // (a new run's), --http and the socket's security flags. A refused
  // command leaves no run dir behind.
  void CheckInput(const RunSource& source) {
    if (!options_.http.empty()) {
      http_ = ParseHttpAddress(options_.http);
      CheckHttpAddress(*http_, options_.http_remote);
    }
    (void)CurveWanted(options_, bind_);
    if (!options_.resume)
      (void)LoadRunConfig(source);
  }

  // What setup refused after it had made the run dir (a store it cannot
  // create): the dir goes again, if this process made it and holds its
  // lock. Without the lock another master may have taken the new dir.
  void RemoveRunDirMadeHere() {
    if (!made_run_dir_ || !lock_)
      return;
    run_.reset();
    lock_.reset();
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
      lock_.emplace(options_.run_dir);
    curve_ = CurveFor(options_, bind_, run_dir_);
    if (curve_)
      curve_->fail_after_requests = options_.hooks.zap_fail_after;
  }

  // The socket, the dispatcher, the run's slot in it and the local workers.
  void StartService() {
    dispatcher_ = MakeDispatcher(options_, bind_, curve_, run_dir_, run_->run_id(),
                                 run_->config().sim, clock_, stop_);
    run_->Attach(*dispatcher_, 0);
    StartLocalWorkers(*dispatcher_, options_, curve_.has_value(), run_dir_);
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
    dashboard.live = {&live_};
    dashboard.sim_executable = SiblingExecutable("molecube-sim");
    dashboard_ = std::make_unique<DashboardServer>(std::move(dashboard));
    dashboard_->Start();
    AnnounceDashboard(*dashboard_, run_dir_ / "dashboard.url");
  }

  // The dashboard's live figures, from the dispatcher's progress (its
  // thread; a copy under a mutex, so the loop never waits on a reader).
  void PublishProgress(const DispatchProgress& p) {
    if (!dashboard_)
      return;
    LiveSnapshot snapshot;
    snapshot.state = "running";
    snapshot.generation = run_->generation();
    snapshot.done = p.done;
    snapshot.total = p.total;
    snapshot.per_second = p.per_second;
    snapshot.workers = p.workers;
    snapshot.worker_rows = dispatcher_->worker_rows();
    const int left = run_->config().stop.generations - run_->generation() - 1;  // after this one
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

  EvolutionOptions EvolutionSettings() {
    const ExperimentConfig& config = run_->config();
    progress_ = std::make_unique<Progress>(isatty(STDERR_FILENO) != 0, config.stop.generations,
                                           config.population_size, config.KeptCount(),
                                           config.sim.trials.count);
    dispatcher_->set_progress([this](const DispatchProgress& p) {
      progress_->Update(run_->generation(), p);
      PublishProgress(p);
    });
    return run_->Settings(
        options_.verify_elites, [this](const GenerationStats& stats, const GenerationRecord& record,
                                       const DispatchTotals& t) {
          progress_->GenerationDone(stats, t, record.wall_seconds);
          if (dashboard_) {  // the stored generation, to the page (the rate stays the last one)
            LiveSnapshot snapshot = live_.Get();
            snapshot.generation = run_->generation();
            snapshot.done = 0;
            snapshot.workers = dispatcher_->workers();
            snapshot.worker_rows = dispatcher_->worker_rows();
            live_.Publish(std::move(snapshot));
          }
        });
  }

  void Finish(const EvolutionOutcome& outcome) {
    const double wall = std::chrono::duration<double>(Steady::now() - session_start_).count();
    run_->Finish(outcome, wall);
    const DispatchTotals totals = dispatcher_->totals();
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
  const std::string bind_;
  bool made_run_dir_ = false;  // the run dir did not exist before this process
  std::optional<RunDirLock> lock_;
  std::optional<CurveServerConfig> curve_;
  std::optional<HttpAddress> http_;  // --http, checked with the other input
  std::optional<RunSession> run_;
  const SteadyClock clock_;  // before the dispatcher, which holds it and the token
  StopToken stop_;           // SIGINT and SIGTERM request it
  std::unique_ptr<Dispatcher> dispatcher_;
  std::unique_ptr<Progress> progress_;
  LiveStatus live_;
  std::unique_ptr<DashboardServer> dashboard_;  // after live_: stopped before it goes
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
