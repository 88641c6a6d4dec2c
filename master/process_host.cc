#include "master/process_host.h"

#include <poll.h>
#include <spdlog/spdlog.h>

#include "common/input_error.h"
#include "common/run_program.h"
#include "master/dashboard/dashboard_urls.h"
#include "master/master_service.h"
#include "master/store/sqlite.h"

namespace molecube {

int ExitCodeOf(const std::exception_ptr& failure, int otherwise) {
  try {
    std::rethrow_exception(failure);
  } catch (const Interrupted&) {
    return kMasterInterrupted;
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return kMasterBadInput;
  } catch (const StoreError& e) {
    spdlog::error("{}", e.what());
    return kMasterBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return otherwise;
  } catch (...) {
    spdlog::error("an unknown failure (not a std::exception)");
    return otherwise;
  }
}

ProcessHost::ProcessHost(const MasterOptions& options, std::filesystem::path dir)
    : options_(options), dir_(std::move(dir)), bind_(BindFor(options, dir_)) {}

void ProcessHost::CheckFlags() {
  if (!options_.http.empty()) {
    http_ = ParseHttpAddress(options_.http);
    CheckHttpAddress(*http_, options_.http_remote);
  }
  (void)CurveWanted(options_, bind_);
}

void ProcessHost::Lock() {
  lock_.emplace(dir_.string());
}

void ProcessHost::Secure() {
  curve_ = CurveFor(options_, bind_, dir_);
  if (curve_)
    curve_->fail_after_requests = options_.hooks.zap_fail_after;
}

void ProcessHost::WaitForStop() {
  while (!stop_.requested()) {
    pollfd wake{stop_.wake_fd(), POLLIN, 0};
    poll(&wake, 1, 1000);
    stop_.Drain();
  }
}

WorkerPool& ProcessHost::StartPool(const std::string& run_id, const SimConfig& sim) {
  pool_ = MakeWorkerPool(options_, bind_, curve_, dir_, run_id, sim, clock_, stop_);
  return *pool_;
}

void ProcessHost::StartLocalWorkers() {
  molecube::StartLocalWorkers(*pool_, options_, curve_.has_value(), dir_);
}

void ProcessHost::StartDashboard(DashboardOptions dashboard,
                                 const std::filesystem::path& url_file) {
  if (!http_)
    return;
  dashboard.address = *http_;
  dashboard.allow_remote = options_.http_remote;
  dashboard.sim_executable = SiblingExecutable("molecube-sim");
  dashboard_ = std::make_unique<DashboardServer>(std::move(dashboard));
  dashboard_->Start();
  if (!url_file.empty())
    AnnounceDashboard(*dashboard_, url_file);
}

void ProcessHost::StopDashboard() {
  if (dashboard_)
    dashboard_->Stop();
}

}  // namespace molecube
