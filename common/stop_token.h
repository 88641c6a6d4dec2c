// A request to stop a long-running loop (the master's worker pool, the
// worker's service, `serve`), made from a signal handler or from another
// thread. The process owns the token and passes it to the loop, so two
// loops in one process (tests, a campaign) each have their own. The one
// static is the signal handler's pointer to the token of a live
// StopOnSignals.
#pragma once

#include <atomic>

namespace molecube {

class StopToken {
 public:
  StopToken();   // makes wake_fd()
  ~StopToken();  // closes it
  StopToken(const StopToken&) = delete;
  StopToken& operator=(const StopToken&) = delete;

  // Async-signal-safe: sets the flag and wakes the loop that waits.
  void Request() noexcept;
  bool requested() const noexcept { return requested_.load(); }

  // An eventfd a Request writes to, open as long as the token lives: a loop
  // that is given the token waits on it (as its own wake-up fd), so that a
  // stop is seen at once, and a signal never writes to an fd that closed.
  int wake_fd() const { return wake_fd_; }
  // Reads what was written to wake_fd() (not the request: that stays).
  void Drain() const noexcept;

 private:
  std::atomic<bool> requested_{false};
  const int wake_fd_;
};

// While it lives, SIGINT and SIGTERM request a stop of `token`; after, they
// find no token (and do nothing more). The last one made wins.
class StopOnSignals {
 public:
  explicit StopOnSignals(StopToken& token);
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  StopToken* previous_;
};

// Writes 1 to an eventfd, if there is one (async-signal-safe).
void WakeFd(int fd) noexcept;

}  // namespace molecube
