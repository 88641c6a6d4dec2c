// Which task goes to which worker, and what happens when a worker or a
// task goes quiet. Pure bookkeeping (no sockets, no clock of its own: the
// caller passes `now`), so every rule is unit-testable:
// - workers pull: a worker gets at most the credit it granted;
// - every dispatch is a new attempt with a deadline; a task whose attempts
//   all died (worker lost) or expired goes back to the front of the queue;
// - when the queue is empty, an idle worker may get a second attempt of a
//   task still running elsewhere (the generation's tail): first result wins;
// - results are matched by task id and attempt, never by connection; a
//   result for a task already done is counted and dropped;
// - several batches may be open at once (a campaign's runs share the
//   workers): their tasks queue in id order, and a batch's tail is only
//   speculated on once nothing is queued at all.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/clock.h"

namespace molecube {

using WorkerKey = std::string;  // the transport's name of a connection

struct SchedulerOptions {
  // The deadline of an attempt before enough results are in to measure:
  std::chrono::milliseconds initial_deadline{120000};
  // Afterwards: factor * p99 of recent attempt durations + margin.
  double deadline_factor = 3.0;
  std::chrono::milliseconds deadline_margin{2000};
  // Second attempts for the tail of a batch (see above).
  bool speculate = true;
};

struct SchedulerCounters {
  int64_t dispatched = 0;    // attempts sent
  int64_t requeued = 0;      // tasks put back after a lost worker or a deadline
  int64_t expired = 0;       // attempts past their deadline
  int64_t speculative = 0;   // second attempts for the tail
  int64_t duplicates = 0;    // results for tasks already done (late or speculative), dropped
  int64_t unknown = 0;       // results for tasks or attempts never dispatched, dropped
  int64_t workers_lost = 0;  // dropped without a goodbye
};

class Scheduler {
 public:
  explicit Scheduler(SchedulerOptions options = {}) : options_(options) {}

  // A batch of `count` tasks with ids first_id, first_id + 1, ..., queued
  // behind those already open. Ids only grow from batch to batch: first_id
  // is at least the end of the last batch added (so an id below the open
  // ones is a late result, not a made-up one). Tasks are dispatched in id
  // order. `excluded[i]`, if given, names the workers (by worker id) that
  // may not run task i: verification wants a different worker than the first.
  void Add(uint64_t first_id, int count, std::vector<std::vector<std::string>> excluded = {});
  // No task open: every task added so far has its result.
  bool Done() const { return open_count_ == 0; }
  int open_count() const { return open_count_; }

  void AddWorker(const WorkerKey& worker, int capacity, std::string worker_id = "");
  // Distinct worker ids connected now.
  int distinct_workers() const;
  bool HasWorker(const WorkerKey& worker) const { return workers_.contains(worker); }
  int worker_count() const { return static_cast<int>(workers_.size()); }
  void Grant(const WorkerKey& worker, int credit);
  // The worker is gone (silent, unreachable, or it said goodbye: lost =
  // false): its attempts die, and tasks without a live attempt go back to
  // the queue.
  void RemoveWorker(const WorkerKey& worker, bool lost = true);
  // Workers whose credit and the queue allow a dispatch now.
  struct Assignment {
    WorkerKey worker;
    std::vector<std::pair<uint64_t, uint32_t>> tasks;  // (task id, attempt)
  };
  std::vector<Assignment> Assign(SteadyTime now);

  enum class ResultFate { kAccepted, kDuplicate, kUnknown };
  // A result for (task, attempt), from `from` (credit goes back to it if it
  // is a known worker).
  ResultFate OnResult(const WorkerKey& from, uint64_t task_id, uint32_t attempt, SteadyTime now);

  // Kills attempts past their deadline; tasks left without one are requeued.
  void ExpireDeadlines(SteadyTime now);

  const SchedulerCounters& counters() const { return counters_; }
  // "" when the bookkeeping agrees with itself (the speculation index holds
  // exactly the tasks not done with one live attempt; each worker's held
  // count is its live attempts), else what disagrees. For the tests.
  std::string InvariantError() const;
  // Tasks held (dispatched, unanswered) by a worker, as the master sees it.
  int Held(const WorkerKey& worker) const;

 private:
  struct Attempt {
    uint32_t attempt;
    WorkerKey worker;
    SteadyTime sent;
    SteadyTime deadline;
  };
  struct Task {
    uint64_t id;
    uint32_t next_attempt = 1;
    bool done = false;
    bool queued = true;
    std::vector<Attempt> live;
    std::vector<std::string> excluded;  // worker ids that may not run it
  };
  struct Worker {
    int capacity = 0;
    int credit = 0;
    int held = 0;
    std::string id;
  };
  bool Excluded(const Task& task, const Worker& worker) const;
  // The task of an id the scheduler holds, or nullptr.
  Task* Find(uint64_t id);
  Task& At(uint64_t id) { return tasks_[id - base_id_]; }
  const Task& At(uint64_t id) const { return tasks_[id - base_id_]; }
  // Drops the done tasks at the front, so the table holds the open batches.
  void Trim();

  std::chrono::milliseconds Deadline() const;
  // Every change of a task's live attempts goes through these, which keep
  // single_live_ true.
  void AddAttempt(uint64_t id, Attempt attempt);
  void DropAttempt(uint64_t id, size_t live_index);
  void Unindex(uint64_t id);
  void Index(uint64_t id);
  void RequeueIfOrphaned(uint64_t id);
  uint64_t PickSpeculation(const WorkerKey& worker) const;  // 0: none
  void Dispatch(uint64_t id, const WorkerKey& worker, SteadyTime now, Assignment* out);

  SchedulerOptions options_;
  SchedulerCounters counters_;
  // The tasks of ids base_id_, base_id_ + 1, ...: every open batch's, and
  // done ones until those before them are done too.
  std::deque<Task> tasks_;
  uint64_t base_id_ = 1;
  uint64_t end_id_ = 1;         // past the last task ever added
  std::deque<uint64_t> queue_;  // task ids
  // The candidates for a second attempt: tasks not done with exactly one
  // live attempt, by that attempt's send time (then index). PickSpeculation
  // takes the oldest one another worker holds, without scanning the tasks:
  // a dispatch decision costs the same with 100 or 100,000 tasks queued.
  std::set<std::pair<SteadyTime, uint64_t>> single_live_;
  int open_count_ = 0;
  std::map<WorkerKey, Worker> workers_;
  std::vector<double> durations_ms_;  // recent accepted attempts, a ring
  size_t next_duration_ = 0;
  std::chrono::milliseconds cached_deadline_{0};
};

}  // namespace molecube
