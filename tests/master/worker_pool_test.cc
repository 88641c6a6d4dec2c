// The worker pool's loop and the runs' queues over a fake transport and a
// fake clock: results in
// genome order whatever worker gives them, twins simulated once, saved
// trials reused, a silent worker dropped on liveness and its tasks done by
// another, a stuck one's tasks expired, a lying worker caught by
// verification and banned, a worker with other physics refused at hello;
// the worker table counts each one's work. No sockets, no sleeps: the
// fake clock moves only while the pool waits with nothing to read. As in
// molecube-master, this thread drives the pool's loop while each run's
// queue evaluates on a thread of its own.
#include "master/dispatch/worker_pool.h"

#include <atomic>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "common/hash.h"
#include "common/proto_codec.h"
#include "common/random_creature.h"
#include "common/rng.h"
#include "master/dispatch/run_queue.h"
#include "tests/master/fake_transport.h"
#include "tests/master/random_genomes.h"

namespace molecube {
namespace {

using testing::FakeClock;
using testing::FakeFitness;
using testing::FakeTransport;
using testing::FakeWorker;

std::vector<Genome> Creatures(int count, uint64_t seed) {
  return testing::RandomGenomes(count, seed);
}

struct Rig {
  explicit Rig(SimConfig sim = {}, DispatchOptions options = {}) {
    auto owned = std::make_unique<FakeTransport>(clock);
    transport = owned.get();
    options.run_id = "test";
    pool = std::make_unique<WorkerPool>(options, sim, std::move(owned), clock);
    queues.push_back(std::make_unique<RunQueue>(*pool, 0, sim.trials));
  }
  int AddRun(const std::string& run_id, const SimConfig& sim) {
    const int run = pool->AddRun(run_id, sim);
    queues.push_back(std::make_unique<RunQueue>(*pool, run, sim.trials));
    return run;
  }
  RunQueue& queue(int run) { return *queues.at(static_cast<size_t>(run)); }

  // `run` on a thread of its own, as a run's search is, while this thread
  // drives the pool's loop until it returns (ServeWhile). The fake clock
  // stands still until the first batch is in: it runs whenever the loop
  // waits, and a test's timing counts from the batch, not from the thread's
  // start.
  template <class F>
  auto Driven(F run) {
    decltype(run()) result;
    std::atomic<bool> returned{false};
    const int64_t before = pool->submitted();
    transport->HoldClockUntil([&, before] {
      return pool->submitted() > before || returned;
    });
    ServeWhile(*pool, [&] {
      result = run();
      returned = true;
    });
    return result;
  }
  std::vector<EvaluationResult> Evaluate(const std::vector<Genome>& genomes) {
    return Driven([&] {
      return queue(0).Evaluate(genomes);
    });
  }
  std::vector<EvaluationResult> Verify(const std::vector<Genome>& genomes,
                                       const std::vector<EvaluationResult>& first) {
    return Driven([&] {
      return queue(0).Verify(genomes, first);
    });
  }

  FakeClock clock;
  FakeTransport* transport;
  std::unique_ptr<WorkerPool> pool;
  std::vector<std::unique_ptr<RunQueue>> queues;
};

TEST(WorkerPool, ResultsComeInGenomeOrderFromAnyWorker) {
  Rig rig;
  rig.transport->Connect("a", {.id = "wa", .capacity = 3});
  rig.transport->Connect("b", {.id = "wb", .capacity = 5});
  const std::vector<Genome> genomes = Creatures(40, 1);
  const std::vector<EvaluationResult> results = rig.Evaluate(genomes);
  ASSERT_EQ(results.size(), genomes.size());
  for (size_t i = 0; i < genomes.size(); ++i) {
    EXPECT_EQ(results[i].fitness, FakeFitness(genomes[i], 0)) << "genome " << i;
    EXPECT_EQ(results[i].status, EvalStatus::kOk);
  }
  EXPECT_GT(rig.transport->worker("a").tasks_done, 0);
  EXPECT_GT(rig.transport->worker("b").tasks_done, 0);
  EXPECT_EQ(rig.queue(0).totals().simulations, 40);
  // The dashboard's worker table counts what each one did.
  const std::vector<WorkerRow> rows = rig.pool->worker_rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].worker_id, "wa");
  EXPECT_EQ(rows[0].tasks_done, rig.transport->worker("a").tasks_done);
  EXPECT_EQ(rows[1].tasks_done, rig.transport->worker("b").tasks_done);
  for (const WorkerRow& r : rows) {
    EXPECT_TRUE(r.connected);
    EXPECT_EQ(r.state, "working");
    EXPECT_EQ(r.lost, 0);
  }
}

TEST(WorkerPool, TwinsAreSimulatedOnceAndSavedTrialsNotAgain) {
  SimConfig sim;
  sim.trials.count = 3;
  sim.trials.friction_range = 0.05;
  Rig rig(sim);
  rig.transport->Connect("a", {.id = "wa"});
  std::vector<Genome> genomes = Creatures(6, 2);
  genomes.push_back(genomes[0]);
  genomes.push_back(genomes[3]);
  SavedTrials saved;
  EvaluationResult kept;
  kept.status = EvalStatus::kOk;
  kept.fitness = 1234.5;  // not what a worker would say: proves it was not simulated
  saved.Add(genomes[1], 2, kept);
  rig.queue(0).set_saved_trials(&saved);
  const std::vector<EvaluationResult> results = rig.Evaluate(genomes);
  const DispatchTotals totals = rig.queue(0).totals();
  EXPECT_EQ(totals.deduplicated, 2);
  EXPECT_EQ(totals.reused, 1);
  EXPECT_EQ(totals.simulations, 6 * 3 - 1);
  EXPECT_EQ(rig.transport->worker("a").tasks_done, 6 * 3 - 1);
  ASSERT_EQ(results.size(), 8u);
  EXPECT_EQ(results[6].fitness, results[0].fitness);
  EXPECT_EQ(results[7].fitness, results[3].fitness);
  ASSERT_EQ(results[1].trials.size(), 3u);
  EXPECT_EQ(results[1].trials[2].fitness, 1234.5);
  EXPECT_EQ(results[1].trials[1].fitness, FakeFitness(genomes[1], 1));
  // The mean of the three trials.
  EXPECT_DOUBLE_EQ(
      results[0].fitness,
      (FakeFitness(genomes[0], 0) + FakeFitness(genomes[0], 1) + FakeFitness(genomes[0], 2)) / 3);
}

TEST(WorkerPool, ASilentWorkerIsDroppedAndItsTasksGoElsewhere) {
  DispatchOptions options;
  options.liveness = std::chrono::milliseconds(3000);
  options.scheduler.speculate = false;  // else the tail goes to b at once
  Rig rig({}, options);
  rig.transport->Connect("mute", {.id = "w-mute", .capacity = 4, .alive = false});
  rig.transport->Connect("b", {.id = "wb", .capacity = 2});
  const std::vector<Genome> genomes = Creatures(12, 3);
  const SteadyTime start = rig.clock.Now();
  const std::vector<EvaluationResult> results = rig.Evaluate(genomes);
  for (size_t i = 0; i < genomes.size(); ++i)
    EXPECT_EQ(results[i].fitness, FakeFitness(genomes[i], 0));
  EXPECT_EQ(rig.transport->worker("b").tasks_done, 12);
  EXPECT_EQ(rig.pool->workers(), 1);
  const DispatchTotals totals = rig.queue(0).totals();
  EXPECT_EQ(totals.scheduler.workers_lost, 1);
  EXPECT_GE(totals.scheduler.requeued, 1);
  // Dropped after its silence, not before.
  EXPECT_GE(rig.clock.Now() - start, options.liveness);
  const std::vector<WorkerRow> rows = rig.pool->worker_rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].worker_id, "wb");  // connected first
  EXPECT_EQ(rows[0].tasks_done, 12);
  EXPECT_EQ(rows[1].worker_id, "w-mute");
  EXPECT_FALSE(rows[1].connected);
  EXPECT_EQ(rows[1].lost, 1);
  EXPECT_EQ(rows[1].state, "lost");
}

TEST(WorkerPool, AWorkerThatHoldsTasksButStillBeatsLosesThemAtTheDeadline) {
  DispatchOptions options;
  options.scheduler.initial_deadline = std::chrono::milliseconds(10000);
  options.scheduler.speculate = false;
  Rig rig({}, options);
  rig.transport->Connect("stuck", {.id = "w-stuck", .capacity = 3, .answers_tasks = false});
  rig.transport->Connect("b", {.id = "wb", .capacity = 1});
  const std::vector<Genome> genomes = Creatures(5, 4);
  const std::vector<EvaluationResult> results = rig.Evaluate(genomes);
  for (size_t i = 0; i < genomes.size(); ++i)
    EXPECT_EQ(results[i].fitness, FakeFitness(genomes[i], 0));
  EXPECT_EQ(rig.pool->workers(), 2);  // alive: only its attempts expired
  EXPECT_GE(rig.queue(0).totals().scheduler.expired, 3);
}

TEST(WorkerPool, VerificationCatchesALiarAndBansIt) {
  DispatchOptions options;
  options.verify_elites = true;
  Rig rig({}, options);
  rig.transport->Connect("liar", {.id = "w-liar", .capacity = 8, .lie = 100});
  rig.transport->Connect("h1", {.id = "w-h1", .capacity = 1});
  rig.transport->Connect("h2", {.id = "w-h2", .capacity = 1});
  const std::vector<Genome> genomes = Creatures(6, 5);
  const std::vector<EvaluationResult> first = rig.Evaluate(genomes);
  const std::vector<EvaluationResult> verified = rig.Verify(genomes, first);
  ASSERT_EQ(verified.size(), genomes.size());
  for (size_t i = 0; i < genomes.size(); ++i) {
    EXPECT_EQ(verified[i].fitness, FakeFitness(genomes[i], 0)) << "genome " << i;
  }
  const std::vector<SuspectEvent> events = rig.queue(0).TakeSuspectEvents();
  ASSERT_GE(events.size(), 2u);
  for (const auto& e : events)
    EXPECT_EQ(e.worker_id, "w-liar");
  EXPECT_EQ(rig.queue(0).totals().suspects, 1);
  EXPECT_EQ(rig.pool->workers(), 2);  // the liar is dropped
  const std::vector<WorkerRow> rows = rig.pool->worker_rows();
  const auto liar = std::find_if(rows.begin(), rows.end(), [](const WorkerRow& r) {
    return r.worker_id == "w-liar";
  });
  ASSERT_NE(liar, rows.end());
  EXPECT_EQ(liar->strikes, static_cast<int>(events.size()));
  EXPECT_FALSE(liar->connected);
  // ... and refused when it says hello again.
  rig.transport->Connect("liar-again", {.id = "w-liar"});
  (void)rig.Evaluate(Creatures(1, 6));
  const std::vector<v1::Envelope>& sent = rig.transport->sent_to("liar-again");
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(sent.front().body_case(), v1::Envelope::kError);
  EXPECT_NE(sent.front().error().reason().find("dropped"), std::string::npos);
}

double OtherPhysics(const v1::Genome& genome, int trial) {
  return FakeFitness(genome, trial) * (1 + 1e-12);
}

TEST(WorkerPool, AWorkerWithOtherPhysicsIsRefusedAtHello) {
  Rig rig;
  std::optional<PhysicsReference> stored;
  rig.pool->set_physics_reference_sink(
      [&](const PhysicsReference& r) {
        stored = r;
      },
      0);
  rig.transport->Connect("a", {.id = "wa"});
  rig.transport->Connect("b", {.id = "wb", .fitness = OtherPhysics});
  const std::vector<Genome> genomes = Creatures(10, 7);
  const std::vector<EvaluationResult> results = rig.Evaluate(genomes);
  for (size_t i = 0; i < genomes.size(); ++i)
    EXPECT_EQ(results[i].fitness, FakeFitness(genomes[i], 0));
  EXPECT_EQ(rig.transport->worker("a").tasks_done, 10);
  EXPECT_EQ(rig.transport->worker("b").tasks_done, 0);
  EXPECT_EQ(rig.pool->workers(), 1);
  const DispatchTotals totals = rig.queue(0).totals();
  EXPECT_EQ(totals.other_physics_refused, 1);
  EXPECT_EQ(totals.calibrations, 2 * static_cast<int64_t>(stored->items.size()));
  // The reference is a's, and b was told why it is refused.
  ASSERT_TRUE(stored);
  ASSERT_FALSE(stored->results.empty());
  EXPECT_EQ(stored->results[0].worker, "wa");
  EXPECT_EQ(stored->results[0].fitness, FakeFitness(GenomeToProto(stored->items[0].genome), 0));
  const v1::Envelope& refusal = rig.transport->sent_to("b").back();
  ASSERT_EQ(refusal.body_case(), v1::Envelope::kError);
  EXPECT_EQ(refusal.error().code(), v1::Error::OTHER_PHYSICS);
  EXPECT_NE(refusal.error().reason().find("fitness"), std::string::npos)
      << refusal.error().reason();
}

TEST(WorkerPool, AStoredReferenceHoldsEvenTheFirstWorker) {
  Rig first;
  std::optional<PhysicsReference> stored;
  first.pool->set_physics_reference_sink(
      [&](const PhysicsReference& r) {
        stored = r;
      },
      0);
  first.transport->Connect("a", {.id = "wa"});
  (void)first.Evaluate(Creatures(2, 8));
  ASSERT_TRUE(stored);
  // A resumed run: its first worker has other physics.
  Rig resumed;
  resumed.pool->set_physics_reference(*stored, 0);
  resumed.transport->Connect("odd", {.id = "w-odd", .fitness = OtherPhysics});
  resumed.transport->Connect("b", {.id = "wb"});
  (void)resumed.Evaluate(Creatures(4, 9));
  EXPECT_EQ(resumed.transport->worker("odd").tasks_done, 0);
  EXPECT_EQ(resumed.transport->worker("b").tasks_done, 4);
  EXPECT_EQ(resumed.queue(0).totals().other_physics_refused, 1);
}

TEST(WorkerPool, AcceptAnyPhysicsAdmitsTheOddWorkerAndSaysSo) {
  DispatchOptions options;
  options.accept_any_physics = true;
  Rig rig({}, options);
  std::vector<std::string> odd;
  rig.pool->set_other_physics_sink(
      [&](const std::string& id, const std::string&) {
        odd.push_back(id);
      },
      0);
  rig.transport->Connect("a", {.id = "wa", .capacity = 1});
  rig.transport->Connect("b", {.id = "wb", .capacity = 1, .fitness = OtherPhysics});
  (void)rig.Evaluate(Creatures(12, 10));
  EXPECT_GT(rig.transport->worker("b").tasks_done, 0);
  EXPECT_EQ(odd, (std::vector<std::string>{"wb"}));
  EXPECT_EQ(rig.queue(0).totals().other_physics_admitted, 1);
}

// A campaign: two runs with their own sim configs on one pool, Serve
// driving the loop on this thread while each run evaluates on its own. Each
// gets its own results in genome order, its own physics reference, its tasks
// under its own sim config, and its own counters.
TEST(WorkerPool, CampaignRunsShareTheWorkers) {
  SimConfig one_trial;
  SimConfig three_trials;
  three_trials.trials.count = 3;
  three_trials.trials.friction_range = 0.05;
  Rig rig(one_trial);
  const int second = rig.AddRun("second", three_trials);
  ASSERT_EQ(second, 1);
  int references = 0;
  for (int run : {0, 1}) {
    rig.pool->set_physics_reference_sink(
        [&](const PhysicsReference&) {
          ++references;
        },
        run);
  }
  rig.transport->Connect("a", {.id = "wa", .capacity = 3});
  rig.transport->Connect("b", {.id = "wb", .capacity = 2});
  const std::vector<Genome> first_genomes = Creatures(20, 11);
  const std::vector<Genome> second_genomes = Creatures(15, 12);
  std::vector<EvaluationResult> first_results, second_results;
  std::atomic<int> finished{0};
  std::thread first, other;
  // The runs' threads start once Serve drives the loop, as a campaign's do.
  rig.pool->Serve([&] {
    if (!first.joinable()) {
      first = std::thread([&] {
        first_results = rig.queue(0).Evaluate(first_genomes);
        (void)rig.queue(0).Evaluate(first_genomes);  // a second generation
        ++finished;
        rig.pool->Wake();
      });
      other = std::thread([&] {
        second_results = rig.queue(second).Evaluate(second_genomes);
        ++finished;
        rig.pool->Wake();
      });
    }
    return finished == 2;
  });
  first.join();
  other.join();
  ASSERT_EQ(first_results.size(), first_genomes.size());
  ASSERT_EQ(second_results.size(), second_genomes.size());
  for (size_t i = 0; i < first_genomes.size(); ++i)
    EXPECT_EQ(first_results[i].fitness, FakeFitness(first_genomes[i], 0)) << "genome " << i;
  for (size_t i = 0; i < second_genomes.size(); ++i) {
    const Genome& g = second_genomes[i];
    EXPECT_DOUBLE_EQ(second_results[i].fitness,
                     (FakeFitness(g, 0) + FakeFitness(g, 1) + FakeFitness(g, 2)) / 3);
  }
  EXPECT_EQ(references, 2);  // each run's from the first worker
  EXPECT_EQ(rig.queue(0).totals().simulations, 2 * 20);
  EXPECT_EQ(rig.queue(1).totals().simulations, 15 * 3);
  // Every batch names its run and that run's sim config, sent with the
  // first batch of that config on each connection.
  const uint64_t hashes[] = {SimConfigHash(SimConfigToProto(one_trial)),
                             SimConfigHash(SimConfigToProto(three_trials))};
  for (const char* key : {"a", "b"}) {
    std::set<uint64_t> sent_configs;
    int tasks = 0;
    for (const v1::Envelope& e : rig.transport->sent_to(key)) {
      if (e.body_case() != v1::Envelope::kTaskBatch)
        continue;
      const v1::TaskBatch& batch = e.task_batch();
      const int run = batch.run_id() == "test" ? 0 : 1;
      ASSERT_EQ(batch.run_id(), run == 0 ? "test" : "second");
      EXPECT_EQ(batch.sim_config_hash(), hashes[run]);
      EXPECT_EQ(batch.has_sim_config(), !sent_configs.contains(hashes[run]));
      sent_configs.insert(hashes[run]);
      for (const v1::Task& task : batch.tasks()) {
        if (!PhysicsCheck::IsCalibrationTask(task.task_id()))
          ++tasks;
        EXPECT_LT(task.trial(), run == 0 ? 1u : 3u);
      }
    }
    EXPECT_EQ(tasks, rig.transport->worker(key).tasks_done);
  }
}

// Verification in a campaign: each run verifies on its own thread while
// Serve drives the loop; the strikes ban the liar from the pool (on the
// loop's thread), and each run keeps the strikes its own results gave.
TEST(WorkerPool, CampaignRunsVerifyAndCatchALiarTogether) {
  DispatchOptions options;
  options.verify_elites = true;
  Rig rig({}, options);
  const int second = rig.AddRun("second", SimConfig{});
  rig.transport->Connect("liar", {.id = "w-liar", .capacity = 8, .lie = 100});
  rig.transport->Connect("h1", {.id = "w-h1", .capacity = 1});
  rig.transport->Connect("h2", {.id = "w-h2", .capacity = 1});
  const std::vector<Genome> genomes[] = {Creatures(6, 21), Creatures(6, 22)};
  std::vector<EvaluationResult> verified[2];
  std::vector<SuspectEvent> events[2];
  std::atomic<int> finished{0};
  std::thread threads[2];
  rig.pool->Serve([&] {
    if (!threads[0].joinable()) {
      for (int run : {0, second}) {
        threads[run] = std::thread([&, run] {
          RunQueue& evaluator = rig.queue(run);
          const std::vector<EvaluationResult> first = evaluator.Evaluate(genomes[run]);
          verified[run] = evaluator.Verify(genomes[run], first);
          events[run] = rig.queue(run).TakeSuspectEvents();
          ++finished;
          rig.pool->Wake();
        });
      }
    }
    return finished == 2;
  });
  for (std::thread& t : threads)
    t.join();
  size_t strikes = 0;
  for (int run : {0, second}) {
    ASSERT_EQ(verified[run].size(), genomes[run].size());
    for (size_t i = 0; i < genomes[run].size(); ++i)
      EXPECT_EQ(verified[run][i].fitness, FakeFitness(genomes[run][i], 0)) << run << " " << i;
    for (const auto& e : events[run])
      EXPECT_EQ(e.worker_id, "w-liar");
    EXPECT_EQ(rig.queue(run).totals().suspects, events[run].empty() ? 0 : 1);
    EXPECT_GT(rig.queue(run).totals().verifications, 0);
    strikes += events[run].size();
  }
  EXPECT_GE(strikes, 2u);
  EXPECT_EQ(rig.pool->workers(), 2);  // the liar is dropped
  const std::vector<WorkerRow> rows = rig.pool->worker_rows();
  const auto liar = std::find_if(rows.begin(), rows.end(), [](const WorkerRow& r) {
    return r.worker_id == "w-liar";
  });
  ASSERT_NE(liar, rows.end());
  EXPECT_EQ(liar->strikes, static_cast<int>(strikes));
  EXPECT_FALSE(liar->connected);
}

// Abandoned (a campaign ends early): a waiting evaluator is released with
// Interrupted, and so is any that comes later.
TEST(WorkerPool, AnAbandonedCampaignReleasesItsEvaluators) {
  Rig rig;
  rig.transport->Connect("a", {.id = "wa", .answers_tasks = false});
  std::atomic<bool> interrupted{false}, submitted{false};
  std::thread waiter;
  int turns = 0;
  rig.pool->Serve([&] {
    if (!waiter.joinable()) {
      waiter = std::thread([&] {
        try {
          submitted = true;
          (void)rig.queue(0).Evaluate(Creatures(3, 13));
        } catch (const Interrupted&) {
          interrupted = true;
        }
      });
    }
    return submitted && ++turns > 50;
  });
  rig.pool->Abandon();
  waiter.join();
  EXPECT_TRUE(interrupted);
  EXPECT_THROW((void)rig.queue(0).Evaluate(Creatures(1, 14)), Interrupted);
}

}  // namespace
}  // namespace molecube
