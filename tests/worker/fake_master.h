// The worker service's unit tests drive it over this in-process master: a
// WorkerTransport whose connection the test raises and drops, messages the
// test delivers and the service's sent messages the test waits for, and a
// clock the test moves. Every message goes through the wire codec both
// ways, as over ZeroMQ. The service runs on its own thread; these calls
// are thread-safe.
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include "common/clock.h"
#include "common/mutex.h"
#include "common/stop_token.h"
#include "common/wire.h"
#include "tests/common/fake_clock.h"
#include "worker/transport.h"

namespace molecube::testing {

class FakeMaster : public WorkerTransport {
 public:
  explicit FakeMaster(const Clock& clock)
      : clock_(clock),
        delivered_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
        down_since_(clock.Now()) {}
  ~FakeMaster() override { close(delivered_fd_); }

  // --- the test's side ---
  // A (re)connect: connections() goes up by one.
  void Connect() {
    MutexLock lock(mutex_);
    ++connections_;
    connected_ = true;
  }
  // The connection drops now (by the fake clock).
  void Disconnect() {
    MutexLock lock(mutex_);
    connected_ = false;
    down_since_ = clock_.Now();
  }
  // A message from the master, encoded and decoded as on the wire.
  // `version` overrides the protocol version it arrives with.
  void Deliver(const v1::Envelope& envelope, std::optional<uint32_t> version = std::nullopt) {
    v1::Envelope received;
    std::string error;
    if (!DecodeEnvelope(EncodeEnvelope(envelope), &received, &error))
      throw std::runtime_error("the test sent a bad envelope: " + error);
    if (version)
      received.set_protocol_version(*version);
    {
      MutexLock lock(mutex_);
      inbox_.push_back(std::move(received));
    }
    WakeFd(delivered_fd_);
  }
  // Waits (real time, up to `timeout`) for the next message the worker
  // sends that `match` accepts, after the last one this returned; the ones
  // skipped stay in Sent(). Nullopt on timeout.
  std::optional<v1::Envelope> Next(const std::function<bool(const v1::Envelope&)>& match,
                                   std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    MutexLock lock(mutex_);
    while (true) {
      for (; scanned_ < sent_.size(); ++scanned_) {
        if (match(sent_[scanned_]))
          return sent_[scanned_++];
      }
      if (!sent_changed_.WaitUntil(lock, deadline) && scanned_ == sent_.size())
        return std::nullopt;
    }
  }
  std::optional<v1::Envelope> Next(v1::Envelope::BodyCase body,
                                   std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    return Next(
        [body](const v1::Envelope& e) {
          return e.body_case() == body;
        },
        timeout);
  }
  std::vector<v1::Envelope> Sent() {
    MutexLock lock(mutex_);
    return {sent_.begin(), sent_.end()};
  }
  int Count(v1::Envelope::BodyCase body) {
    MutexLock lock(mutex_);
    int n = 0;
    for (const v1::Envelope& e : sent_)
      n += e.body_case() == body ? 1 : 0;
    return n;
  }
  bool closed() {
    MutexLock lock(mutex_);
    return closed_;
  }

  // --- the service's side (WorkerTransport) ---
  int connections() const override {
    MutexLock lock(mutex_);
    return connections_;
  }
  bool connected() const override {
    MutexLock lock(mutex_);
    return connected_;
  }
  SteadyTime down_since() const override {
    MutexLock lock(mutex_);
    return down_since_;
  }
  void Close(std::chrono::milliseconds) override {
    MutexLock lock(mutex_);
    closed_ = true;
  }
  bool Send(const v1::Envelope& envelope) override {
    v1::Envelope sent;
    std::string error;
    if (!DecodeEnvelope(EncodeEnvelope(envelope), &sent, &error))
      throw std::runtime_error("the worker sent a bad envelope: " + error);
    {
      MutexLock lock(mutex_);
      if (!connected_)
        return false;  // as a DEALER with no peer: not taken
      sent_.push_back(std::move(sent));
    }
    sent_changed_.NotifyAll();
    return true;
  }
  void Wait(std::chrono::milliseconds timeout, int wake_fd) override {
    pollfd fds[] = {{wake_fd, POLLIN, 0}, {delivered_fd_, POLLIN, 0}};
    poll(fds, 2, static_cast<int>(timeout.count()));
    uint64_t drained;
    (void)!read(delivered_fd_, &drained, sizeof drained);
  }
  std::optional<v1::Envelope> Receive() override {
    MutexLock lock(mutex_);
    if (inbox_.empty())
      return std::nullopt;
    v1::Envelope envelope = std::move(inbox_.front());
    inbox_.pop_front();
    return envelope;
  }

 private:
  const Clock& clock_;
  const int delivered_fd_;
  mutable Mutex mutex_;
  CondVar sent_changed_;
  SteadyTime down_since_ MOLECUBE_GUARDED_BY(mutex_);  // as a socket: down from the start
  int connections_ MOLECUBE_GUARDED_BY(mutex_) = 0;
  bool connected_ MOLECUBE_GUARDED_BY(mutex_) = false;
  bool closed_ MOLECUBE_GUARDED_BY(mutex_) = false;
  std::deque<v1::Envelope> inbox_ MOLECUBE_GUARDED_BY(mutex_);
  std::deque<v1::Envelope> sent_ MOLECUBE_GUARDED_BY(mutex_);
  size_t scanned_ MOLECUBE_GUARDED_BY(mutex_) = 0;
};

}  // namespace molecube::testing
