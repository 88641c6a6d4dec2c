// A request to stop a long-running loop (the master's dispatcher, the
// worker's service), made from a signal handler or from another thread.
// The process owns the token and passes it to the loop, so two loops in one
// process (tests, a campaign) each have their own. The one static is the
// signal handler's pointer to the process's token (StopOnSignals).
#pragma once

#include <atomic>

namespace molecube {

class StopToken {
 public:
  // Async-signal-safe: sets the flag and wakes the loop that waits.
  void Request() noexcept;
  bool requested() const noexcept { return requested_.load(); }

  // The eventfd a Request writes to, so that a loop blocked in poll() sees
  // the request at once; -1 for none. The loop clears it before it closes
  // the fd.
  void set_wake_fd(int fd) noexcept { wake_fd_.store(fd); }

 private:
  std::atomic<bool> requested_{false};
  std::atomic<int> wake_fd_{-1};
};

// SIGINT and SIGTERM request a stop of `token` (which must outlive the
// process's handling of signals); the last one installed wins.
void StopOnSignals(StopToken& token);

// Writes 1 to an eventfd, if there is one (async-signal-safe).
void WakeFd(int fd) noexcept;

}  // namespace molecube
