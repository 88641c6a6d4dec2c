#include "common/stop_token.h"

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <system_error>

#include <sys/eventfd.h>
#include <unistd.h>

namespace molecube {

namespace {

// The signal handler's only way to the process's token.
std::atomic<StopToken*> g_signalled_token{nullptr};

void OnSignal(int) {
  if (StopToken* token = g_signalled_token.load())
    token->Request();
}

int NewEventFd() {
  const int fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (fd < 0)
    throw std::system_error(errno, std::generic_category(), "eventfd for a stop token");
  return fd;
}

}  // namespace

void WakeFd(int fd) noexcept {
  const uint64_t one = 1;
  if (fd >= 0)
    (void)!write(fd, &one, sizeof one);
}

StopToken::StopToken() : wake_fd_(NewEventFd()) {}

StopToken::~StopToken() {
  close(wake_fd_);
}

void StopToken::Request() noexcept {
  requested_.store(true);
  WakeFd(wake_fd_);
}

void StopToken::Drain() const noexcept {
  uint64_t drained = 0;
  (void)!read(wake_fd_, &drained, sizeof drained);
}

StopOnSignals::StopOnSignals(StopToken& token) : previous_(g_signalled_token.exchange(&token)) {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

StopOnSignals::~StopOnSignals() {
  g_signalled_token.store(previous_);
}

}  // namespace molecube
