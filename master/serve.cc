// `molecube-master serve`: the dashboard over finished or running run dirs,
// from their run.db alone, until SIGINT or SIGTERM.
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "common/input_error.h"
#include "common/run_program.h"
#include "master/dashboard/dashboard_server.h"
#include "master/experiment.h"
#include "master/process_host.h"
#include "master/store/run_store.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;

// A run dir, or a campaign's dir: every run dir directly in it, by name.
std::vector<std::string> ExpandRunDirs(const std::vector<std::string>& given) {
  std::vector<std::string> dirs;
  for (const std::string& dir : given) {
    if (fs::exists(RunStore::PathIn(dir))) {
      dirs.push_back(dir);
      continue;
    }
    std::vector<std::string> inside;
    if (fs::is_directory(dir)) {
      for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        if (e.is_directory() && fs::exists(RunStore::PathIn(e.path().string())))
          inside.push_back(e.path().string());
      }
    }
    if (inside.empty()) {
      throw InputError(fmt::format(
          "--run-dir {}: no run.db there, nor in any folder in it (not a run dir or a campaign's)",
          dir));
    }
    std::sort(inside.begin(), inside.end());
    dirs.insert(dirs.end(), inside.begin(), inside.end());
  }
  return dirs;
}

}  // namespace

int RunServe(const ServeOptions& options) {
  MasterOptions master;  // no run: the dashboard's flags and the signals only
  master.http = options.http;
  master.http_remote = options.http_remote;
  ProcessHost host(master, {});
  host.HandleSignals();
  size_t runs = 0;
  try {
    if (options.http.empty())
      throw InputError("--http: give ADDR:PORT, :PORT or PORT for the dashboard");
    host.CheckFlags();
    DashboardOptions dashboard;
    dashboard.run_dirs = ExpandRunDirs(options.run_dirs);
    runs = dashboard.run_dirs.size();
    for (const std::string& dir : dashboard.run_dirs)
      RunStore::Open(dir, /*read_only=*/true);  // a broken run.db is refused now, by name
    dashboard.replay_cache = options.replay_cache;
    host.StartDashboard(std::move(dashboard), {});
  } catch (...) {  // bad input (2), or an address that cannot be bound (1)
    return ExitCodeOf(std::current_exception());
  }
  // The links go to standard output, the command's own; the log (standard
  // error, often kept in files others read) never holds the token.
  const DashboardServer& server = *host.dashboard();
  spdlog::info("dashboard of {} run(s): {}{}", runs, fmt::join(server.urls(false), " "),
               server.has_token() ? " (with their token on standard output)" : "");
  for (const std::string& url : server.urls(true))
    std::cout << url << "\n";
  std::cout << std::flush;
  try {
    host.WaitForStop();
  } catch (...) {
    host.StopDashboard();
    return ExitCodeOf(std::current_exception());
  }
  spdlog::info("dashboard stopping (SIGINT or SIGTERM)");
  host.StopDashboard();
  return kMasterOk;
}

}  // namespace molecube
