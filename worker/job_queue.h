// What the worker's simulation threads and its I/O thread share: the tasks
// not started, the count running, and the results not sent yet. The I/O
// thread pushes and takes results; each simulation thread pops, simulates
// and hands its result back, which wakes the I/O thread's poll.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/mutex.h"
#include "common/sim_config.h"
#include "molecube/v1/wire.pb.h"

namespace molecube {

struct Job {
  uint64_t task_id = 0;
  uint32_t attempt = 0;
  v1::Genome genome;
  uint32_t trial = 0;  // of the config's trials
  std::shared_ptr<const SimConfig> config;
  std::string config_error;  // the config itself was out of range
};

class JobQueue {
 public:
  // `wake_fd`: an eventfd written when a result is in.
  explicit JobQueue(int wake_fd) : wake_fd_(wake_fd) {}

  void Push(std::vector<Job> jobs);
  // Blocks until a job or Close; nullopt once closed and empty.
  std::optional<Job> Pop();
  // A popped job's result.
  void Done(v1::TaskResult result);
  std::vector<v1::TaskResult> TakeDone();
  // Jobs not started, removed from the queue (handed back on stop).
  std::vector<Job> TakeQueued();
  // Queued, running and done but not taken.
  int Held();
  int Running();
  // Pop returns nullopt from now on, once the queue is empty.
  void Close();

 private:
  const int wake_fd_;
  Mutex mutex_;
  CondVar pushed_;
  std::deque<Job> queue_ MOLECUBE_GUARDED_BY(mutex_);
  std::vector<v1::TaskResult> done_ MOLECUBE_GUARDED_BY(mutex_);
  int running_ MOLECUBE_GUARDED_BY(mutex_) = 0;
  bool closed_ MOLECUBE_GUARDED_BY(mutex_) = false;
};

}  // namespace molecube
