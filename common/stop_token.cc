#include "common/stop_token.h"

#include <csignal>
#include <cstdint>

#include <unistd.h>

namespace molecube {

namespace {

// The signal handler's only way to the process's token.
std::atomic<StopToken*> g_signalled_token{nullptr};

void OnSignal(int) {
  if (StopToken* token = g_signalled_token.load())
    token->Request();
}

}  // namespace

void WakeFd(int fd) noexcept {
  const uint64_t one = 1;
  if (fd >= 0)
    (void)!write(fd, &one, sizeof one);
}

void StopToken::Request() noexcept {
  requested_.store(true);
  WakeFd(wake_fd_.load());
}

void StopOnSignals(StopToken& token) {
  g_signalled_token.store(&token);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

}  // namespace molecube
