// The dashboard: a small HTTP server (cpp-httplib, its own threads) with a
// page and a JSON API over one or more run dirs (docs/dashboard.md). For the
// master's own run (--http) it also serves the LiveSnapshot; `molecube-master
// serve` serves finished or running run dirs from their run.db alone.
// It never touches the run: it reads run.db read-only and a snapshot copy,
// so it cannot slow the evolution. Bad requests get 4xx, never a crash.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "master/dashboard/live_status.h"
#include "master/dashboard/replay_cache.h"

namespace httplib {
class Server;
}

namespace molecube {

// Where to listen: "ADDR:PORT", ":PORT" or "PORT" (loopback). Port 0: any
// free port (url() tells which). Throws InputError naming the bad part.
struct HttpAddress {
  std::string host = "127.0.0.1";
  int port = 0;
};
HttpAddress ParseHttpAddress(const std::string& text);
bool IsLoopbackHost(const std::string& host);
// Beyond loopback only with allow_remote (--http-remote): else InputError.
void CheckHttpAddress(const HttpAddress& address, bool allow_remote);

struct DashboardOptions {
  HttpAddress address;
  // Beyond loopback the dashboard needs this explicit consent, and then
  // every request must carry the token (?token=, then a cookie).
  bool allow_remote = false;
  std::vector<std::string> run_dirs;
  // The live figures of the runs this master evolves, by the index of
  // run_dirs (missing or null: a run served from its run.db alone).
  std::vector<LiveStatus*> live;
  // A campaign's own figures (runs done of all, its rate, its ETA, its
  // workers: CampaignJson), or null. The event stream follows it when set,
  // else the first run's live figures.
  LiveStatus* campaign = nullptr;
  std::string javascript_dir = "/usr/share/javascript";  // Debian's libjs-chart.js, libjs-three
  std::string sim_executable;                            // the replay helper (molecube-sim)
  std::string replay_cache;  // where replays are cached; "" for ReplayCache's default
  int max_streams = 4;       // open event streams; each holds one of the server's threads
};

class DashboardServer {
 public:
  explicit DashboardServer(DashboardOptions options);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  // Binds and starts serving. Throws InputError (beyond loopback without
  // allow_remote) or std::runtime_error (the address cannot be bound).
  void Start();
  // Wakes the event streams and stops; idempotent.
  void Stop();
  // The page's addresses, one per host it can be reached by
  // (ReachableHosts), with the token when there is one and with_token.
  std::vector<std::string> urls(bool with_token) const;
  // The first of them, with the token.
  std::string url() const;
  bool has_token() const { return !token_.empty(); }

 private:
  // Every route, in four groups: the guards (the token, errors, the
  // refused methods), the page and its scripts, the JSON API, the events.
  void Routes();
  void GuardRoutes();
  void PageRoutes();
  void ApiRoutes();
  void EventRoutes();
  nlohmann::json AllStatuses() const;
  // Run `index`'s live figures, or null.
  LiveStatus* LiveOf(size_t index) const;
  const std::string& RunDir(const std::string& index_text) const;  // throws std::out_of_range

  DashboardOptions options_;
  std::unique_ptr<httplib::Server> server_;
  std::unique_ptr<ReplayCache> replays_;
  std::thread thread_;
  std::string token_;
  int port_ = 0;
  std::atomic<int> streams_{0};
  std::atomic<bool> stopping_{false};
  LiveStatus idle_;  // what streams wait on without a live run
};

}  // namespace molecube
