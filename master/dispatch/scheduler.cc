#include "master/dispatch/scheduler.h"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "common/check.h"

namespace molecube {

namespace {
constexpr size_t kDurationWindow = 1000;
constexpr size_t kMinDurations = 20;
}  // namespace

void Scheduler::Add(uint64_t first_id, int count, std::vector<std::vector<std::string>> excluded) {
  MOLECUBE_CHECK(first_id >= end_id_, "task ids must grow: {} after {}", first_id, end_id_);
  if (tasks_.empty()) {
    base_id_ = first_id;
  } else {
    // Ids between the batches (none in the pool's use) stand in as done.
    for (uint64_t id = end_id_; id < first_id; ++id) {
      Task gap;
      gap.id = id;
      gap.done = true;
      gap.queued = false;
      tasks_.push_back(std::move(gap));
    }
  }
  for (int i = 0; i < count; ++i) {
    Task task;
    task.id = first_id + static_cast<uint64_t>(i);
    if (static_cast<size_t>(i) < excluded.size())
      task.excluded = std::move(excluded[static_cast<size_t>(i)]);
    tasks_.push_back(std::move(task));
    queue_.push_back(first_id + static_cast<uint64_t>(i));
  }
  end_id_ = first_id + static_cast<uint64_t>(count);
  open_count_ += count;
}

Scheduler::Task* Scheduler::Find(uint64_t id) {
  if (id < base_id_ || id - base_id_ >= tasks_.size())
    return nullptr;
  return &tasks_[id - base_id_];
}

void Scheduler::Trim() {
  while (!tasks_.empty() && tasks_.front().done) {
    tasks_.pop_front();
    ++base_id_;
  }
  if (tasks_.empty())
    base_id_ = end_id_;
}

void Scheduler::AddWorker(const WorkerKey& worker, int capacity, std::string worker_id) {
  if (workers_.contains(worker))
    RemoveWorker(worker, false);
  Worker w;
  w.capacity = capacity;
  w.id = std::move(worker_id);
  workers_[worker] = w;
}

int Scheduler::distinct_workers() const {
  std::set<std::string> ids;
  for (const auto& [key, w] : workers_)
    ids.insert(w.id.empty() ? key : w.id);
  return static_cast<int>(ids.size());
}

bool Scheduler::Excluded(const Task& task, const Worker& worker) const {
  return !task.excluded.empty() &&
         std::find(task.excluded.begin(), task.excluded.end(), worker.id) != task.excluded.end();
}

void Scheduler::Grant(const WorkerKey& worker, int credit) {
  auto it = workers_.find(worker);
  if (it == workers_.end())
    return;
  // A worker never holds more than its capacity, whatever it asks for.
  it->second.credit = std::min(it->second.credit + credit, it->second.capacity);
}

int Scheduler::Held(const WorkerKey& worker) const {
  auto it = workers_.find(worker);
  return it == workers_.end() ? 0 : it->second.held;
}

void Scheduler::Unindex(uint64_t id) {
  const Task& task = At(id);
  if (task.live.size() == 1)
    single_live_.erase({task.live[0].sent, id});
}

void Scheduler::Index(uint64_t id) {
  const Task& task = At(id);
  if (!task.done && task.live.size() == 1)
    single_live_.insert({task.live[0].sent, id});
}

void Scheduler::AddAttempt(uint64_t id, Attempt attempt) {
  Unindex(id);
  At(id).live.push_back(std::move(attempt));
  Index(id);
}

void Scheduler::DropAttempt(uint64_t id, size_t live_index) {
  Task& task = At(id);
  auto w = workers_.find(task.live[live_index].worker);
  if (w != workers_.end())
    --w->second.held;
  Unindex(id);
  task.live.erase(task.live.begin() + static_cast<std::ptrdiff_t>(live_index));
  Index(id);
}

void Scheduler::RequeueIfOrphaned(uint64_t id) {
  Task& task = At(id);
  if (task.done || task.queued || !task.live.empty())
    return;
  task.queued = true;
  queue_.push_front(id);  // the tail of a generation is what everyone waits for
  ++counters_.requeued;
}

void Scheduler::RemoveWorker(const WorkerKey& worker, bool lost) {
  if (workers_.erase(worker) == 0)
    return;
  if (lost)
    ++counters_.workers_lost;
  for (Task& task : tasks_) {
    if (task.live.empty())
      continue;
    Unindex(task.id);
    std::erase_if(task.live, [&](const Attempt& a) {
      return a.worker == worker;
    });
    Index(task.id);
    RequeueIfOrphaned(task.id);
  }
}

std::chrono::milliseconds Scheduler::Deadline() const {
  return cached_deadline_.count() > 0 ? cached_deadline_ : options_.initial_deadline;
}

void Scheduler::Dispatch(uint64_t id, const WorkerKey& key, SteadyTime now, Assignment* out) {
  Task& task = At(id);
  Worker& worker = workers_.at(key);
  const uint32_t attempt = task.next_attempt++;
  AddAttempt(id, {attempt, key, now, now + Deadline()});
  --worker.credit;
  ++worker.held;
  ++counters_.dispatched;
  out->tasks.emplace_back(task.id, attempt);
}

uint64_t Scheduler::PickSpeculation(const WorkerKey& worker) const {
  // The task running longest with a single live attempt elsewhere: the
  // oldest candidate that is not this worker's own (at most its capacity
  // of them come first) nor excluded for it.
  const Worker& w = workers_.at(worker);
  for (const auto& [sent, id] : single_live_) {
    const Task& task = At(id);
    if (task.live[0].worker != worker && !Excluded(task, w))
      return id;
  }
  return 0;
}

std::vector<Scheduler::Assignment> Scheduler::Assign(SteadyTime now) {
  std::vector<Assignment> out;
  for (auto& [key, worker] : workers_) {
    if (worker.credit <= 0)
      continue;
    Assignment assignment;
    assignment.worker = key;
    for (auto it = queue_.begin(); worker.credit > 0 && it != queue_.end();) {
      Task* task = Find(*it);  // none: done and trimmed
      if (!task || task->done) {
        if (task)
          task->queued = false;
        it = queue_.erase(it);
        continue;
      }
      if (Excluded(*task, worker)) {  // left for another worker
        ++it;
        continue;
      }
      task->queued = false;
      const uint64_t id = *it;
      it = queue_.erase(it);
      Dispatch(id, key, now, &assignment);
    }
    // An idle worker at the tail takes a second attempt of a straggler.
    if (options_.speculate && queue_.empty() && worker.held == 0 && worker.credit > 0) {
      if (const uint64_t id = PickSpeculation(key); id != 0) {
        Dispatch(id, key, now, &assignment);
        ++counters_.speculative;
      }
    }
    if (!assignment.tasks.empty())
      out.push_back(std::move(assignment));
  }
  return out;
}

Scheduler::ResultFate Scheduler::OnResult(const WorkerKey& from, uint64_t task_id, uint32_t attempt,
                                          SteadyTime now) {
  // Every result returns the worker's credit for the attempt it held.
  if (auto w = workers_.find(from); w != workers_.end()) {
    w->second.credit = std::min(w->second.credit + 1, w->second.capacity);
  }
  if (task_id >= 1 && task_id < base_id_) {
    ++counters_.duplicates;  // an earlier batch's task, done long ago (ids only grow)
    return ResultFate::kDuplicate;
  }
  if (task_id == 0 || task_id >= base_id_ + tasks_.size()) {
    ++counters_.unknown;  // never dispatched: made up
    return ResultFate::kUnknown;
  }
  const uint64_t index = task_id;
  Task& task = At(task_id);
  if (attempt == 0 || attempt >= task.next_attempt) {
    ++counters_.unknown;
    return ResultFate::kUnknown;
  }
  if (task.done) {
    ++counters_.duplicates;
    for (size_t i = 0; i < task.live.size(); ++i) {
      if (task.live[i].attempt == attempt) {
        DropAttempt(index, i);
        break;
      }
    }
    return ResultFate::kDuplicate;
  }
  for (const Attempt& a : task.live) {
    if (a.attempt != attempt)
      continue;
    const double ms = std::chrono::duration<double, std::milli>(now - a.sent).count();
    if (durations_ms_.size() < kDurationWindow) {
      durations_ms_.push_back(ms);
    } else {
      durations_ms_[next_duration_ % kDurationWindow] = ms;
    }
    ++next_duration_;
    if (next_duration_ >= kMinDurations && next_duration_ % 50 == 0) {
      std::vector<double> sorted = durations_ms_;
      std::sort(sorted.begin(), sorted.end());
      const double p99 = sorted[static_cast<size_t>(0.99 * static_cast<double>(sorted.size() - 1))];
      cached_deadline_ =
          std::chrono::milliseconds(static_cast<int64_t>(options_.deadline_factor * p99)) +
          options_.deadline_margin;
    }
    break;
  }
  // The first result wins, whichever attempt it answers; the others die.
  Unindex(index);
  task.done = true;
  --open_count_;
  while (!task.live.empty())
    DropAttempt(index, task.live.size() - 1);
  Trim();
  return ResultFate::kAccepted;
}

std::string Scheduler::InvariantError() const {
  std::set<std::pair<SteadyTime, uint64_t>> expected;
  std::map<WorkerKey, int> held;
  int open = 0;
  for (const Task& task : tasks_) {
    open += task.done ? 0 : 1;
    if (!task.done && task.live.size() == 1)
      expected.insert({task.live[0].sent, task.id});
    if (task.done && !task.live.empty())
      return fmt::format("task {} is done with live attempts", task.id);
    if (task.live.size() > 2)
      return fmt::format("task {} has more than two live attempts", task.id);
    if (task.live.size() == 2 && task.live[0].worker == task.live[1].worker)
      return fmt::format("task {} runs twice on worker {}", task.id, task.live[0].worker);
    for (const Attempt& a : task.live)
      ++held[a.worker];
  }
  if (open != open_count_)
    return fmt::format("{} task(s) open, the count says {}", open, open_count_);
  if (!tasks_.empty() && tasks_.front().done)
    return fmt::format("done task {} left at the front of the table", tasks_.front().id);
  if (expected != single_live_) {
    return fmt::format("the speculation index holds {} task(s), the tasks say {}",
                       single_live_.size(), expected.size());
  }
  for (const auto& [key, worker] : workers_) {
    if (worker.held != held[key])
      return fmt::format("worker {} holds {}, its attempts say {}", key, worker.held, held[key]);
  }
  return "";
}

void Scheduler::ExpireDeadlines(SteadyTime now) {
  for (Task& task : tasks_) {
    if (task.done)
      continue;
    for (size_t j = task.live.size(); j-- > 0;) {
      if (task.live[j].deadline <= now) {
        DropAttempt(task.id, j);
        ++counters_.expired;
      }
    }
    RequeueIfOrphaned(task.id);
  }
}

}  // namespace molecube
