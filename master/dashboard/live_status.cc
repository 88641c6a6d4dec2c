#include "master/dashboard/live_status.h"

namespace molecube {

void LiveStatus::Publish(LiveSnapshot snapshot) {
  {
    MutexLock lock(mutex_);
    snapshot.version = snapshot_.version + 1;
    snapshot_ = std::move(snapshot);
  }
  changed_.NotifyAll();
}

LiveSnapshot LiveStatus::Get() const {
  MutexLock lock(mutex_);
  return snapshot_;
}

bool LiveStatus::WaitNewer(uint64_t version, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  MutexLock lock(mutex_);
  while (!stopped_ && snapshot_.version <= version && changed_.WaitUntil(lock, deadline)) {
  }
  return !stopped_;
}

bool LiveStatus::Pause(std::chrono::milliseconds duration) const {
  const auto deadline = std::chrono::steady_clock::now() + duration;
  MutexLock lock(mutex_);
  while (!stopped_ && changed_.WaitUntil(lock, deadline)) {
  }
  return !stopped_;
}

void LiveStatus::Stop() {
  {
    MutexLock lock(mutex_);
    stopped_ = true;
  }
  changed_.NotifyAll();
}

}  // namespace molecube
