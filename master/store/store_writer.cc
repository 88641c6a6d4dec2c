#include "master/store/store_writer.h"

#include <chrono>
#include <ctime>
#include <utility>

#include <spdlog/spdlog.h>

namespace molecube {

StoreWriter::StoreWriter()
    : thread_([this] {
        Loop();
      }),
      native_(thread_.native_handle()) {}

StoreWriter::~StoreWriter() {
  {
    MutexLock lock(mutex_);
    stopping_ = true;
  }
  posted_.NotifyAll();
  thread_.join();
  MutexLock lock(mutex_);
  if (failure_ && !failure_reported_) {
    try {
      std::rethrow_exception(failure_);
    } catch (const std::exception& e) {
      spdlog::error("a run store write failed: {}", e.what());
    }
  }
}

void StoreWriter::Post(std::function<void()> write) {
  {
    MutexLock lock(mutex_);
    RethrowFailure();
    queue_.push_back(std::move(write));
  }
  posted_.NotifyOne();
}

void StoreWriter::Drain() {
  const auto start = std::chrono::steady_clock::now();
  MutexLock lock(mutex_);
  while (!(queue_.empty() && !writing_) && !failure_)
    idle_.Wait(lock);
  waited_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RethrowFailure();
}

double StoreWriter::cpu_seconds() const {
  clockid_t clock;
  timespec t{};
  if (pthread_getcpuclockid(native_, &clock) != 0 || clock_gettime(clock, &t) != 0)
    return 0;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double StoreWriter::waited_seconds() const {
  MutexLock lock(mutex_);
  return waited_seconds_;
}

void StoreWriter::RethrowFailure() {
  if (failure_) {
    failure_reported_ = true;
    std::rethrow_exception(failure_);
  }
}

void StoreWriter::Loop() {
  pthread_setname_np(pthread_self(), "store-writer");  // for top -H, perf and gdb
  MutexLock lock(mutex_);
  while (true) {
    while (queue_.empty() && !stopping_)
      posted_.Wait(lock);
    if (queue_.empty() || failure_)
      break;  // stopping, with everything written, or nothing more may be
    std::function<void()> write = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    lock.Unlock();
    std::exception_ptr failure;
    try {
      write();
    } catch (...) {
      failure = std::current_exception();
    }
    lock.Lock();
    writing_ = false;
    if (failure) {
      failure_ = failure;
      queue_.clear();
    }
    idle_.NotifyAll();
  }
  idle_.NotifyAll();
}

}  // namespace molecube
