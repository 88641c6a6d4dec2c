// `molecube-master --workers N`: N molecube-worker processes as children of
// the master, connected to its endpoint. A child that dies is restarted
// (with a pause if it keeps dying at once); on exit every child is stopped,
// and a child whose master is SIGKILLed dies with it (PR_SET_PDEATHSIG), so
// no process is ever left behind.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include <sys/types.h>

#include "common/run_program.h"  // SiblingExecutable, for the workers' path

namespace molecube {

// What the pool starts local workers with (WorkerPool::StartLocalWorkers).
struct LocalWorkerSpec {
  std::string executable;  // "": molecube-worker beside this executable
  int threads = 1;
  std::string log_level = "info";
  std::vector<std::string> extra_arguments;  // e.g. {"--synthetic-ms", "50"}
};

class LocalWorkers {
 public:
  // `arguments` follow the executable name, e.g. {"--connect", endpoint}.
  LocalWorkers(std::string executable, std::vector<std::string> arguments, int count);
  ~LocalWorkers();  // Stop()
  LocalWorkers(const LocalWorkers&) = delete;
  LocalWorkers& operator=(const LocalWorkers&) = delete;

  // Reaps children that died and starts replacements. Call it often.
  void Supervise();
  // SIGTERM to every child, up to `grace` for them to exit, then SIGKILL.
  void Stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

  int count() const { return static_cast<int>(children_.size()); }
  int restarts() const { return restarts_; }
  std::vector<pid_t> pids() const;

 private:
  struct Child {
    pid_t pid = -1;
    std::chrono::steady_clock::time_point started;
    std::chrono::steady_clock::time_point restart_at;  // when pid < 0
    int quick_deaths = 0;
  };
  pid_t Spawn();

  std::string executable_;
  std::vector<std::string> arguments_;
  std::vector<Child> children_;
  int restarts_ = 0;
  bool stopped_ = false;
};

}  // namespace molecube
