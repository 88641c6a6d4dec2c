// A run store's writes on a thread of their own, one at a time in the order
// they were posted, so that generation g's checkpoint is written while
// generation g+1 is evaluated (docs/performance.md, table 6). A write that
// throws stops the queue: the writes after it are dropped, since they would
// land out of order (a generation's results after a checkpoint that is not
// there), and the error is rethrown to the next Post or Drain.
#pragma once

#include <deque>
#include <exception>
#include <functional>
#include <thread>

#include <pthread.h>

#include "common/mutex.h"

namespace molecube {

class StoreWriter {
 public:
  StoreWriter();
  // Writes what is still queued (nothing computed is lost on the way out),
  // unless a write failed; then joins the thread.
  ~StoreWriter();
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  // Queues a write; first rethrows the failure of an earlier one.
  void Post(std::function<void()> write);
  // Waits until every posted write is done; rethrows the first failure.
  void Drain();

  // Where the time goes (service_bench, table 6): the CPU seconds of the
  // writer's thread, and the seconds Drain's callers waited for it.
  double cpu_seconds() const;
  double waited_seconds() const;

 private:
  void Loop();
  void RethrowFailure() MOLECUBE_REQUIRES(mutex_);

  mutable Mutex mutex_;
  CondVar posted_;
  CondVar idle_;
  std::deque<std::function<void()>> queue_ MOLECUBE_GUARDED_BY(mutex_);
  bool writing_ MOLECUBE_GUARDED_BY(mutex_) = false;
  bool stopping_ MOLECUBE_GUARDED_BY(mutex_) = false;
  std::exception_ptr failure_ MOLECUBE_GUARDED_BY(mutex_);
  bool failure_reported_ MOLECUBE_GUARDED_BY(mutex_) = false;
  double waited_seconds_ MOLECUBE_GUARDED_BY(mutex_) = 0;
  std::thread thread_;  // last: started once the rest is set up
  pthread_t native_;    // thread_'s, for its CPU clock
};

}  // namespace molecube
