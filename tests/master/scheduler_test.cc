// The scheduler's rules, one by one: credit, attempts, requeue after a lost
// worker or a deadline, first result wins, the tail's second attempts; and
// its bookkeeping (the speculation index among it) over random histories.
#include "master/dispatch/scheduler.h"

#include <random>

#include <gtest/gtest.h>

namespace molecube {
namespace {

using std::chrono::milliseconds;
using Fate = Scheduler::ResultFate;

SteadyTime T(int ms) {
  return SteadyTime{} + milliseconds(ms);
}

int Count(const std::vector<Scheduler::Assignment>& assignments, const WorkerKey& worker) {
  for (const auto& a : assignments) {
    if (a.worker == worker)
      return static_cast<int>(a.tasks.size());
  }
  return 0;
}

TEST(Scheduler, AWorkerGetsNoMoreThanItsCredit) {
  Scheduler s;
  s.Add(1, 10);
  s.AddWorker("a", 3);
  s.Grant("a", 100);  // asks for more than its capacity
  auto first = s.Assign(T(0));
  ASSERT_EQ(Count(first, "a"), 3);
  EXPECT_EQ(first[0].tasks[0], std::make_pair(uint64_t{1}, uint32_t{1}));
  EXPECT_TRUE(s.Assign(T(1)).empty());
  EXPECT_EQ(s.OnResult("a", 1, 1, T(5)), Fate::kAccepted);
  EXPECT_EQ(Count(s.Assign(T(6)), "a"), 1);  // one result, one credit
  EXPECT_EQ(s.Held("a"), 3);
}

TEST(Scheduler, ALostWorkersTasksComeBackWithANewAttempt) {
  SchedulerOptions options;
  options.speculate = false;
  Scheduler s(options);
  s.Add(1, 4);
  s.AddWorker("a", 2);
  s.Grant("a", 2);
  ASSERT_EQ(Count(s.Assign(T(0)), "a"), 2);  // tasks 1, 2
  s.AddWorker("b", 4);
  s.Grant("b", 4);
  ASSERT_EQ(Count(s.Assign(T(0)), "b"), 2);  // tasks 3, 4
  s.RemoveWorker("a");
  EXPECT_EQ(s.counters().requeued, 2);
  EXPECT_EQ(s.counters().workers_lost, 1);
  s.Grant("b", 2);
  const auto again = s.Assign(T(10));
  ASSERT_EQ(Count(again, "b"), 2);
  // Requeued at the front, each with attempt 2.
  for (const auto& [task, attempt] : again[0].tasks) {
    EXPECT_TRUE(task == 1 || task == 2);
    EXPECT_EQ(attempt, 2u);
  }
}

TEST(Scheduler, TheFirstResultWinsAndLateOnesAreCounted) {
  SchedulerOptions options;
  options.speculate = false;
  Scheduler s(options);
  s.Add(1, 1);
  s.AddWorker("a", 1);
  s.Grant("a", 1);
  s.Assign(T(0));
  s.RemoveWorker("a");  // attempt 1 dies with its worker ...
  s.AddWorker("b", 1);
  s.Grant("b", 1);
  s.Assign(T(1));  // ... attempt 2 goes to b
  // a comes back with attempt 1 first: it is a valid result, and it wins.
  EXPECT_EQ(s.OnResult("a-reconnected", 1, 1, T(2)), Fate::kAccepted);
  EXPECT_TRUE(s.Done());
  EXPECT_EQ(s.OnResult("b", 1, 2, T(3)), Fate::kDuplicate);
  EXPECT_EQ(s.counters().duplicates, 1);
  EXPECT_EQ(s.Held("b"), 0);
}

TEST(Scheduler, ResultsForTasksNeverDispatchedAreUnknown) {
  Scheduler s;
  s.Add(100, 2);
  s.AddWorker("a", 2);
  s.Grant("a", 1);
  s.Assign(T(0));                                            // task 100, attempt 1
  EXPECT_EQ(s.OnResult("a", 100, 2, T(1)), Fate::kUnknown);  // attempt not sent yet
  EXPECT_EQ(s.OnResult("a", 101, 1, T(1)), Fate::kUnknown);  // task not sent yet
  EXPECT_EQ(s.OnResult("a", 5000, 1, T(1)), Fate::kUnknown);
  EXPECT_EQ(s.OnResult("x", 0, 1, T(1)), Fate::kUnknown);
  EXPECT_EQ(s.OnResult("a", 42, 1, T(1)), Fate::kDuplicate);  // an earlier batch
  EXPECT_EQ(s.counters().unknown, 4);
  EXPECT_FALSE(s.Done());
}

TEST(Scheduler, AnAttemptPastItsDeadlineIsRequeued) {
  SchedulerOptions options;
  options.initial_deadline = milliseconds(1000);
  options.speculate = false;
  Scheduler s(options);
  s.Add(1, 1);
  s.AddWorker("slow", 1);
  s.AddWorker("fast", 1);
  s.Grant("slow", 1);
  ASSERT_EQ(Count(s.Assign(T(0)), "slow"), 1);
  s.ExpireDeadlines(T(999));
  EXPECT_EQ(s.counters().expired, 0);
  s.ExpireDeadlines(T(1000));
  EXPECT_EQ(s.counters().expired, 1);
  EXPECT_EQ(s.counters().requeued, 1);
  s.Grant("fast", 1);
  const auto again = s.Assign(T(1001));
  ASSERT_EQ(Count(again, "fast"), 1);
  EXPECT_EQ(again[0].tasks[0].second, 2u);
}

TEST(Scheduler, TheDeadlineFollowsMeasuredTaskTimes) {
  SchedulerOptions options;
  options.initial_deadline = milliseconds(100000);
  options.speculate = false;
  Scheduler s(options);
  s.Add(1, 101);
  s.AddWorker("a", 1);
  s.Grant("a", 1);
  int now = 0;
  for (uint64_t id = 1; id <= 100; ++id) {  // every task takes 50 ms
    s.Assign(T(now));
    now += 50;
    ASSERT_EQ(s.OnResult("a", id, 1, T(now)), Fate::kAccepted);
  }
  s.Assign(T(now));  // task 101: deadline 3 x 50 ms + 2 s
  s.ExpireDeadlines(T(now + 2149));
  EXPECT_EQ(s.counters().expired, 0);
  s.ExpireDeadlines(T(now + 2151));
  EXPECT_EQ(s.counters().expired, 1);
}

TEST(Scheduler, AnIdleWorkerAtTheTailTakesASecondAttempt) {
  Scheduler s;
  s.Add(1, 2);
  s.AddWorker("a", 2);
  s.Grant("a", 2);
  ASSERT_EQ(Count(s.Assign(T(0)), "a"), 2);
  s.AddWorker("b", 1);
  s.Grant("b", 1);
  const auto tail = s.Assign(T(10));
  ASSERT_EQ(Count(tail, "b"), 1);
  EXPECT_EQ(tail[0].tasks[0].second, 2u);
  EXPECT_EQ(s.counters().speculative, 1);
  // Never a third attempt, and never back to the worker that runs it.
  s.AddWorker("c", 1);
  s.Grant("c", 1);
  const auto more = s.Assign(T(20));
  ASSERT_EQ(Count(more, "c"), 1);
  EXPECT_NE(more[0].tasks[0].first, tail[0].tasks[0].first);
  s.AddWorker("d", 1);
  s.Grant("d", 1);
  EXPECT_TRUE(s.Assign(T(30)).empty());
}

// A campaign's runs share the workers: a second batch queues behind the
// first while it is open, an idle worker takes the next batch's tasks
// rather than second attempts of the first's tail, and a result for a task
// of a batch long done is a duplicate.
TEST(Scheduler, BatchesOpenTogetherQueueInOrder) {
  Scheduler s;
  s.Add(1, 2);
  s.AddWorker("a", 1);
  s.Grant("a", 1);
  ASSERT_EQ(s.Assign(T(0))[0].tasks[0].first, 1u);
  s.Add(3, 2);  // another run's batch
  EXPECT_EQ(s.open_count(), 4);
  s.AddWorker("b", 1);
  s.Grant("b", 1);
  ASSERT_EQ(s.Assign(T(1))[0].tasks[0].first, 2u);
  EXPECT_EQ(s.OnResult("a", 1, 1, T(2)), Fate::kAccepted);
  // Task 2 is the first batch's straggler, but a's next task is queued.
  const auto next = s.Assign(T(3));
  ASSERT_EQ(Count(next, "a"), 1);
  EXPECT_EQ(next[0].tasks[0], std::make_pair(uint64_t{3}, uint32_t{1}));
  EXPECT_EQ(s.counters().speculative, 0);
  EXPECT_EQ(s.OnResult("b", 2, 1, T(4)), Fate::kAccepted);
  EXPECT_EQ(s.OnResult("a", 1, 1, T(5)), Fate::kDuplicate);  // trimmed already
  EXPECT_EQ(s.open_count(), 2);
  EXPECT_EQ(s.InvariantError(), "");
  EXPECT_FALSE(s.Done());
}

TEST(Scheduler, AGoodbyeIsNotALoss) {
  Scheduler s;
  s.Add(1, 1);
  s.AddWorker("a", 1);
  s.RemoveWorker("a", /*lost=*/false);
  EXPECT_EQ(s.counters().workers_lost, 0);
  EXPECT_EQ(s.worker_count(), 0);
}

// Many random histories with a fixed seed: workers join, leave and get
// lost, take credit, answer (late, twice, or with made-up attempts), and
// deadlines pass; after every step the bookkeeping agrees with itself, and
// every batch ends done with each task accepted once.
TEST(Scheduler, RandomHistoriesKeepTheBookkeepingTrue) {
  std::mt19937_64 rng(20261217);
  auto below = [&](int n) {
    return static_cast<int>(rng() % static_cast<uint64_t>(n));
  };
  for (int history = 0; history < 300; ++history) {
    SchedulerOptions options;
    options.initial_deadline = milliseconds(50 + below(200));
    Scheduler s(options);
    const int tasks = 1 + below(60);
    std::vector<std::vector<std::string>> excluded(static_cast<size_t>(tasks));
    for (auto& e : excluded) {
      if (below(8) == 0)
        e.push_back("id" + std::to_string(below(5)));
    }
    s.Add(1, tasks, excluded);
    // Up to two more batches join while the first is open (a campaign's
    // runs), ids following on.
    int added = tasks, batches_left = below(3);
    struct Sent {
      WorkerKey worker;
      uint64_t task;
      uint32_t attempt;
    };
    std::vector<Sent> sent;
    int now = 0, accepted = 0, next_worker = 0;
    auto add_worker = [&] {
      const WorkerKey key = "w" + std::to_string(next_worker++);
      s.AddWorker(key, 1 + below(4), "id" + std::to_string(below(5)));
      s.Grant(key, 1 + below(4));
    };
    add_worker();
    for (int step = 0; step < 4000 && !s.Done(); ++step) {
      now += below(40);
      if (batches_left > 0 && below(30) == 0) {
        const int more = 1 + below(30);
        s.Add(static_cast<uint64_t>(added) + 1, more);
        added += more;
        --batches_left;
      }
      switch (below(10)) {
        case 0:
          if (s.worker_count() < 5)
            add_worker();
          break;
        case 1:
          if (below(4) == 0 && !sent.empty())  // a worker lost or gone, maybe an old one
            s.RemoveWorker(sent[static_cast<size_t>(below(static_cast<int>(sent.size())))].worker,
                           below(2) == 0);
          break;
        case 2:
          s.ExpireDeadlines(T(now));
          break;
        case 3:
        case 4:
          for (auto& a : s.Assign(T(now))) {
            for (const auto& [task, attempt] : a.tasks)
              sent.push_back({a.worker, task, attempt});
          }
          break;
        default:
          if (!sent.empty()) {
            const size_t i = static_cast<size_t>(below(static_cast<int>(sent.size())));
            const Sent r = sent[i];
            const uint32_t attempt = below(20) == 0 ? r.attempt + 7 : r.attempt;  // made up
            if (s.OnResult(r.worker, r.task, attempt, T(now)) == Fate::kAccepted)
              ++accepted;
            if (below(3) != 0)  // sometimes the same result comes again
              sent.erase(sent.begin() + static_cast<std::ptrdiff_t>(i));
          }
      }
      if (s.worker_count() == 0)
        add_worker();
      ASSERT_EQ(s.InvariantError(), "") << "history " << history << " step " << step;
    }
    ASSERT_TRUE(s.Done()) << "history " << history;
    EXPECT_EQ(accepted, added) << "history " << history;
  }
}

}  // namespace
}  // namespace molecube
