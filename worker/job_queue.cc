#include "worker/job_queue.h"

#include <iterator>
#include <utility>

#include "common/stop_token.h"

namespace molecube {

void JobQueue::Push(std::vector<Job> jobs) {
  {
    MutexLock lock(mutex_);
    for (Job& j : jobs)
      queue_.push_back(std::move(j));
  }
  pushed_.NotifyAll();
}

std::optional<Job> JobQueue::Pop() {
  MutexLock lock(mutex_);
  while (!closed_ && queue_.empty())
    pushed_.Wait(lock);
  if (queue_.empty())
    return std::nullopt;
  Job job = std::move(queue_.front());
  queue_.pop_front();
  ++running_;
  return job;
}

void JobQueue::Done(v1::TaskResult result) {
  {
    MutexLock lock(mutex_);
    --running_;
    done_.push_back(std::move(result));
  }
  WakeFd(wake_fd_);
}

std::vector<v1::TaskResult> JobQueue::TakeDone() {
  MutexLock lock(mutex_);
  return std::exchange(done_, {});
}

std::vector<Job> JobQueue::TakeQueued() {
  MutexLock lock(mutex_);
  std::vector<Job> jobs(std::make_move_iterator(queue_.begin()),
                        std::make_move_iterator(queue_.end()));
  queue_.clear();
  return jobs;
}

int JobQueue::Held() {
  MutexLock lock(mutex_);
  return static_cast<int>(queue_.size() + done_.size()) + running_;
}

int JobQueue::Running() {
  MutexLock lock(mutex_);
  return running_;
}

void JobQueue::Close() {
  {
    MutexLock lock(mutex_);
    closed_ = true;
  }
  pushed_.NotifyAll();
}

}  // namespace molecube
