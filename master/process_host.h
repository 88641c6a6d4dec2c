// What every long-running molecube-master command holds, in the order it
// takes it, and how it ends: the dir's lock (one master per run dir or
// campaign dir), the socket's security (CURVE by MasterOptions' rules), the
// stop request and the signals that make it, the worker pool with its
// local workers, and the dashboard; then one exit code. A run
// (experiment.cc), a campaign (campaign_run.cc) and `serve` (serve.cc) are
// each a sequence of their own steps over one host.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "common/clock.h"
#include "common/stop_token.h"
#include "master/dashboard/dashboard_server.h"
#include "master/dashboard/live_status.h"
#include "master/dispatch/worker_pool.h"
#include "master/dispatch/zmq_transport.h"
#include "master/experiment.h"
#include "master/run_dir_lock.h"

namespace molecube {

// The exit code of a command that threw `failure`: kMasterInterrupted for
// a stop request, kMasterBadInput for what the user must fix (InputError,
// StoreError), and `otherwise` for anything else: kMasterFailed, or
// kMasterBadInput while the command still reads its input. Every failure
// but a stop request is logged as an error.
int ExitCodeOf(const std::exception_ptr& failure, int otherwise = kMasterFailed);

class ProcessHost {
 public:
  // `dir`: where the lock, the keys, the endpoint file and the ipc socket
  // go (the run dir, or the campaign's dir).
  ProcessHost(const MasterOptions& options, std::filesystem::path dir);
  // The members' order stops the dashboard first, then the pool, and the
  // lock goes last.
  ~ProcessHost() = default;
  ProcessHost(const ProcessHost&) = delete;
  ProcessHost& operator=(const ProcessHost&) = delete;

  // What can be checked before anything is written: --http and the
  // socket's security flags. Throws InputError.
  void CheckFlags();
  // The dir's lock; throws InputError naming the master that holds it.
  void Lock();
  bool locked() const { return lock_.has_value(); }
  // CURVE's keys (made in the dir when none are given); after Lock.
  void Secure();
  // SIGINT and SIGTERM request a stop from now on.
  void HandleSignals() { signals_.emplace(stop_); }
  StopToken& stop() { return stop_; }
  // Blocks until a stop is requested (`serve`).
  void WaitForStop();

  // The worker pool on the bind address, with run `run_id` as its run 0;
  // local workers start with StartLocalWorkers, once every run has joined.
  WorkerPool& StartPool(const std::string& run_id, const SimConfig& sim);
  void StartLocalWorkers();
  WorkerPool* pool() { return pool_.get(); }
  const WorkerPool* pool() const { return pool_.get(); }

  // --http: the dashboard (docs/dashboard.md) over `dashboard`'s run dirs
  // and live figures; its URL to the log and to `url_file` (unless empty:
  // then the caller announces it). No --http: nothing.
  void StartDashboard(DashboardOptions dashboard, const std::filesystem::path& url_file);
  bool has_dashboard() const { return dashboard_ != nullptr; }
  const DashboardServer* dashboard() const { return dashboard_.get(); }
  void StopDashboard();

 private:
  const MasterOptions& options_;
  const std::filesystem::path dir_;
  const std::string bind_;
  std::optional<HttpAddress> http_;
  std::optional<RunDirLock> lock_;
  std::optional<CurveServerConfig> curve_;
  StopToken stop_;
  std::optional<StopOnSignals> signals_;  // after stop_: gone first
  const SteadyClock clock_;               // before the pool, which holds it and the token
  std::unique_ptr<WorkerPool> pool_;
  std::unique_ptr<DashboardServer> dashboard_;  // after the pool: stopped before it goes
};

}  // namespace molecube
