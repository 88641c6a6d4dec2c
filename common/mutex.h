// A mutex, its scoped lock and a condition variable that clang's
// thread-safety analysis understands (libstdc++'s std::mutex carries no
// capability attributes, so -Wthread-safety cannot check code that uses it).
// Shared state says which mutex guards it, and functions which mutex they
// need held:
//
//   Mutex mutex_;
//   std::deque<Job> queue_ MOLECUBE_GUARDED_BY(mutex_);
//   void PushLocked(Job job) MOLECUBE_REQUIRES(mutex_);
//
// tools/thread-safety.sh compiles every source with clang and
// -Werror=thread-safety (in .ci/run): touching `queue_` without holding
// `mutex_` does not pass. With GCC the attributes expand to nothing.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

#if defined(__clang__)
#define MOLECUBE_THREAD_ANNOTATION(x) __attribute__((x))
#else
#define MOLECUBE_THREAD_ANNOTATION(x)
#endif

#define MOLECUBE_CAPABILITY(name) MOLECUBE_THREAD_ANNOTATION(capability(name))
#define MOLECUBE_SCOPED_CAPABILITY MOLECUBE_THREAD_ANNOTATION(scoped_lockable)
#define MOLECUBE_GUARDED_BY(mutex) MOLECUBE_THREAD_ANNOTATION(guarded_by(mutex))
#define MOLECUBE_PT_GUARDED_BY(mutex) MOLECUBE_THREAD_ANNOTATION(pt_guarded_by(mutex))
#define MOLECUBE_REQUIRES(...) MOLECUBE_THREAD_ANNOTATION(requires_capability(__VA_ARGS__))
#define MOLECUBE_EXCLUDES(...) MOLECUBE_THREAD_ANNOTATION(locks_excluded(__VA_ARGS__))
#define MOLECUBE_ACQUIRE(...) MOLECUBE_THREAD_ANNOTATION(acquire_capability(__VA_ARGS__))
#define MOLECUBE_RELEASE(...) MOLECUBE_THREAD_ANNOTATION(release_capability(__VA_ARGS__))
#define MOLECUBE_RETURN_CAPABILITY(x) MOLECUBE_THREAD_ANNOTATION(lock_returned(x))
#define MOLECUBE_NO_THREAD_SAFETY_ANALYSIS MOLECUBE_THREAD_ANNOTATION(no_thread_safety_analysis)

namespace molecube {

class MOLECUBE_CAPABILITY("mutex") Mutex {
 public:
  void lock() MOLECUBE_ACQUIRE() { mutex_.lock(); }
  void unlock() MOLECUBE_RELEASE() { mutex_.unlock(); }

 private:
  friend class MutexLock;
  std::mutex mutex_;
};

// Holds a Mutex for its scope. Unlock/Lock let a scope drop it around work
// that must not run under it (a callback, a send).
class MOLECUBE_SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex& mutex) MOLECUBE_ACQUIRE(mutex) : lock_(mutex.mutex_) {}
  ~MutexLock() MOLECUBE_RELEASE() = default;
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

  void Unlock() MOLECUBE_RELEASE() { lock_.unlock(); }
  void Lock() MOLECUBE_ACQUIRE() { lock_.lock(); }

 private:
  friend class CondVar;
  std::unique_lock<std::mutex> lock_;
};

// Waits release the lock and hold it again on return, so the analysis sees
// the mutex held throughout. Callers loop on their condition:
//   while (queue_.empty()) changed_.Wait(lock);
class CondVar {
 public:
  void Wait(MutexLock& lock) { cv_.wait(lock.lock_); }
  // False once `deadline` has passed.
  bool WaitUntil(MutexLock& lock, std::chrono::steady_clock::time_point deadline) {
    return cv_.wait_until(lock.lock_, deadline) == std::cv_status::no_timeout;
  }
  void NotifyOne() { cv_.notify_one(); }
  void NotifyAll() { cv_.notify_all(); }

 private:
  std::condition_variable cv_;
};

}  // namespace molecube
