#include "master/dispatch/local_workers.h"

#include <csignal>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace molecube {

namespace {
using Clock = std::chrono::steady_clock;
// A child that dies sooner than this after its start counts as a quick
// death; repeated quick deaths back off up to 30 s between restarts.
constexpr auto kQuickDeath = std::chrono::seconds(2);
}  // namespace

LocalWorkers::LocalWorkers(std::string executable, std::vector<std::string> arguments, int count)
    : executable_(std::move(executable)), arguments_(std::move(arguments)) {
  if (access(executable_.c_str(), X_OK) != 0) {
    throw std::runtime_error(fmt::format("cannot run local workers: {}: {}", executable_,
                                         std::generic_category().message(errno)));
  }
  for (int i = 0; i < count; ++i) {
    Child child;
    child.pid = Spawn();
    child.started = Clock::now();
    children_.push_back(child);
  }
}

LocalWorkers::~LocalWorkers() {
  Stop();
}

pid_t LocalWorkers::Spawn() {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(executable_.c_str()));
  for (const std::string& a : arguments_)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0)
    throw std::runtime_error(fmt::format("fork: {}", std::generic_category().message(errno)));
  if (pid == 0) {
    // Die with the master, even if it is SIGKILLed; and do not miss a
    // master that died before this line.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent)
      _exit(1);
    // Ctrl-C on the terminal reaches the whole foreground group; the master
    // stops its workers itself, in order.
    setpgid(0, 0);
    execv(argv[0], argv.data());
    _exit(127);
  }
  spdlog::debug("started local worker pid {}", pid);
  return pid;
}

void LocalWorkers::Supervise() {
  if (stopped_)
    return;
  const auto now = Clock::now();
  for (Child& child : children_) {
    if (child.pid > 0) {
      int status = 0;
      if (waitpid(child.pid, &status, WNOHANG) != child.pid)
        continue;
      const std::string how = WIFSIGNALED(status) ? fmt::format("signal {}", WTERMSIG(status))
                                                  : fmt::format("exit {}", WEXITSTATUS(status));
      child.quick_deaths = now - child.started < kQuickDeath ? child.quick_deaths + 1 : 0;
      const auto pause =
          std::chrono::seconds(std::min(30, child.quick_deaths * child.quick_deaths));
      spdlog::warn("local worker pid {} ended ({}); restarting{}", child.pid, how,
                   pause.count() > 0 ? fmt::format(" in {} s", pause.count()) : "");
      child.pid = -1;
      child.restart_at = now + pause;
    }
    if (child.pid < 0 && now >= child.restart_at) {
      child.pid = Spawn();
      child.started = now;
      ++restarts_;
    }
  }
}

void LocalWorkers::Stop(std::chrono::milliseconds grace) {
  if (stopped_)
    return;
  stopped_ = true;
  for (const Child& child : children_) {
    if (child.pid > 0)
      kill(child.pid, SIGTERM);
  }
  const auto deadline = Clock::now() + grace;
  for (Child& child : children_) {
    while (child.pid > 0) {
      if (waitpid(child.pid, nullptr, WNOHANG) == child.pid) {
        child.pid = -1;
      } else if (Clock::now() >= deadline) {
        spdlog::warn("local worker pid {} did not stop in time: killed", child.pid);
        kill(child.pid, SIGKILL);
        waitpid(child.pid, nullptr, 0);
        child.pid = -1;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
}

std::vector<pid_t> LocalWorkers::pids() const {
  std::vector<pid_t> out;
  for (const Child& c : children_) {
    if (c.pid > 0)
      out.push_back(c.pid);
  }
  return out;
}

}  // namespace molecube
