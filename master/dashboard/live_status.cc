#include "master/dashboard/live_status.h"

namespace molecube {

void LiveStatus::Publish(LiveSnapshot snapshot) {
  {
    std::lock_guard lock(mutex_);
    snapshot.version = snapshot_.version + 1;
    snapshot_ = std::move(snapshot);
  }
  changed_.notify_all();
}

LiveSnapshot LiveStatus::Get() const {
  std::lock_guard lock(mutex_);
  return snapshot_;
}

bool LiveStatus::WaitNewer(uint64_t version, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] {
    return stopped_ || snapshot_.version > version;
  });
  return !stopped_;
}

bool LiveStatus::Pause(std::chrono::milliseconds duration) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, duration, [&] {
    return stopped_;
  });
  return !stopped_;
}

void LiveStatus::Stop() {
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  changed_.notify_all();
}

}  // namespace molecube
