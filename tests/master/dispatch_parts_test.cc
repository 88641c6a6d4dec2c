// The worker pool's and the run queue's parts on their own: the batch plan (twins, saved
// trials), verification's arbitration and rounds, the peer registry's
// liveness, hellos, strikes and bans, the physics check's calibration set
// and verdicts. Pure logic: no transport at all.
#include <gtest/gtest.h>

#include "common/random_creature.h"
#include "common/rng.h"
#include "common/validity.h"
#include "common/wire.h"
#include "master/dispatch/deduplicator.h"
#include "master/dispatch/peer_registry.h"
#include "master/dispatch/physics_check.h"
#include "master/dispatch/verification.h"
#include "tests/master/random_genomes.h"

namespace molecube {
namespace {

using std::chrono::milliseconds;

std::vector<Genome> Creatures(int count, uint64_t seed) {
  return testing::RandomGenomes(count, seed);
}

EvaluationResult Ok(double fitness, const std::string& worker = "") {
  EvaluationResult r;
  r.status = EvalStatus::kOk;
  r.fitness = fitness;
  r.worker = worker;
  return r;
}

TEST(BatchPlan, RandomBatchesWithTwinsGiveEachGenomeItsDistinctResult) {
  Rng rng(7);
  const std::vector<Genome> pool = Creatures(10, 8);
  for (int round = 0; round < 50; ++round) {
    std::vector<Genome> batch;
    const int size = 1 + static_cast<int>(rng.UniformInt(0, 30));
    for (int i = 0; i < size; ++i)
      batch.push_back(pool[static_cast<size_t>(rng.UniformInt(0, 9))]);
    TrialSpec trials;
    trials.count = 1 + static_cast<int>(rng.UniformInt(0, 3));
    BatchPlan plan(batch, trials, nullptr);
    GenomeMap<int> distinct;
    for (const Genome& g : batch)
      distinct[g] = 1;
    ASSERT_EQ(plan.tasks().size(), distinct.size() * static_cast<size_t>(trials.count));
    EXPECT_EQ(plan.twins(), size - static_cast<int>(distinct.size()));
    // A result per task that names its genome and trial.
    std::vector<EvaluationResult> fresh;
    for (const TrialTask& t : plan.tasks()) {
      fresh.push_back(Ok(static_cast<double>(GenomeHash(*t.genome) % 1000) + 0.001 * t.trial));
    }
    const std::vector<EvaluationResult> results = std::move(plan).Results(fresh);
    ASSERT_EQ(results.size(), batch.size());
    for (size_t i = 0; i < batch.size(); ++i) {
      double sum = 0;
      for (int k = 0; k < trials.count; ++k)
        sum += static_cast<double>(GenomeHash(batch[i]) % 1000) + 0.001 * k;
      EXPECT_DOUBLE_EQ(results[i].fitness, sum / trials.count)
          << "round " << round << " genome " << i;
    }
  }
}

TEST(BatchPlan, SavedTrialsAreNotTasks) {
  const std::vector<Genome> genomes = Creatures(3, 9);
  TrialSpec trials;
  trials.count = 2;
  SavedTrials saved;
  saved.Add(genomes[0], 1, Ok(5));
  saved.Add(genomes[2], 0, Ok(6));
  saved.Add(genomes[2], 1, Ok(7));
  EXPECT_EQ(saved.size(), 3u);
  EXPECT_FALSE(saved.Find(genomes[1], 0));
  EXPECT_FALSE(saved.Find(genomes[0], 0));
  BatchPlan plan(genomes, trials, &saved);
  EXPECT_EQ(plan.reused(), 3);
  ASSERT_EQ(plan.tasks().size(), 3u);
  EXPECT_EQ(plan.tasks()[0].genome, &genomes[0]);
  EXPECT_EQ(plan.tasks()[0].trial, 0);
  const std::vector<EvaluationResult> results = std::move(plan).Results({Ok(1), Ok(2), Ok(3)});
  EXPECT_DOUBLE_EQ(results[0].fitness, (1 + 5) / 2.0);
  EXPECT_DOUBLE_EQ(results[1].fitness, (2 + 3) / 2.0);
  EXPECT_DOUBLE_EQ(results[2].fitness, (6 + 7) / 2.0);
}

TEST(Arbitrate, TheFirstTwoThatAgreeWinAndEveryOtherOpinionDissents) {
  EXPECT_FALSE(Arbitrate(std::vector<EvaluationResult>{Ok(1, "a")}).agreed);
  EXPECT_FALSE(Arbitrate(std::vector<EvaluationResult>{Ok(1, "a"), Ok(2, "b")}).agreed);
  const Verdict v =
      Arbitrate(std::vector<EvaluationResult>{Ok(9, "liar"), Ok(1, "b"), Ok(1, "c"), Ok(3, "d")});
  ASSERT_TRUE(v.agreed);
  EXPECT_EQ(v.agreed->fitness, 1);
  EXPECT_EQ(v.agreed->worker, "b");
  EXPECT_EQ(v.dissenters, (std::vector<size_t>{0, 3}));
  // Same fitness, other status: not the same outcome.
  EvaluationResult unstable = Ok(1, "e");
  unstable.status = EvalStatus::kUnstable;
  EXPECT_FALSE(Arbitrate(std::vector<EvaluationResult>{unstable, Ok(1, "f")}).agreed);
}

TEST(Arbitrate, RandomOpinionsAgreeOnlyWhenTwoShareAnOutcome) {
  Rng rng(11);
  for (int round = 0; round < 500; ++round) {
    std::vector<EvaluationResult> opinions;
    const int n = 1 + static_cast<int>(rng.UniformInt(0, 5));
    for (int i = 0; i < n; ++i)
      opinions.push_back(Ok(static_cast<double>(rng.UniformInt(0, 3))));
    const Verdict v = Arbitrate(opinions);
    bool pair = false;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j)
        pair |= opinions[i].fitness == opinions[j].fitness;
    }
    ASSERT_EQ(v.agreed.has_value(), pair) << "round " << round;
    if (!pair)
      continue;
    size_t agreeing = 0;
    for (const EvaluationResult& o : opinions)
      agreeing += o.fitness == v.agreed->fitness;
    EXPECT_GE(agreeing, 2u);
    EXPECT_EQ(v.dissenters.size(), opinions.size() - agreeing);
  }
}

TEST(Verification, RoundsExcludeEarlierWorkersAndStrikeTheDissenter) {
  const std::vector<Genome> genomes = Creatures(2, 12);
  EvaluationResult honest = Ok(7.5);
  honest.trials = {Ok(7, "a"), Ok(8, "a")};
  EvaluationResult lied = Ok(4);
  lied.trials = {Ok(3, "liar"), Ok(5, "liar")};
  const std::vector<EvaluationResult> first{honest, lied};
  Verification v(genomes, first);
  std::vector<Verification::Request> round = v.NextRound();
  ASSERT_EQ(round.size(), 4u);  // each trial of each genome
  EXPECT_EQ(round[0].excluded, (std::vector<std::string>{"a"}));
  EXPECT_EQ(round[3].genome, 1u);
  EXPECT_EQ(round[3].trial, 1);
  EXPECT_EQ(round[3].excluded, (std::vector<std::string>{"liar"}));
  // Genome 0 confirmed; the liar's trials contradicted by b.
  EXPECT_TRUE(
      v.Record(std::vector<EvaluationResult>{Ok(7, "b"), Ok(8, "b"), Ok(30, "b"), Ok(50, "b")})
          .empty());
  round = v.NextRound();
  ASSERT_EQ(round.size(), 2u);
  EXPECT_EQ(round[0].excluded, (std::vector<std::string>{"liar", "b"}));
  const std::vector<Verification::Strike> strikes =
      v.Record(std::vector<EvaluationResult>{Ok(30, "c"), Ok(50, "c")});
  ASSERT_EQ(strikes.size(), 2u);
  EXPECT_EQ(strikes[0].worker_id, "liar");
  EXPECT_NE(strikes[0].detail.find("trial 0"), std::string::npos);
  EXPECT_TRUE(v.NextRound().empty());
  const std::vector<EvaluationResult> results = v.Results(TrialSpec{.count = 2});
  EXPECT_EQ(results[0].fitness, 7.5);
  EXPECT_EQ(results[1].fitness, 40);
}

TEST(Verification, NoAgreementAfterFiveOpinionsIsUnstable) {
  const std::vector<Genome> genomes = Creatures(1, 13);
  Verification v(genomes, std::vector<EvaluationResult>{Ok(1, "a")});
  int rounds = 0;
  for (auto round = v.NextRound(); !round.empty(); round = v.NextRound()) {
    ++rounds;
    EXPECT_TRUE(v.Record(std::vector<EvaluationResult>{
                             Ok(1 + rounds, std::string(1, static_cast<char>('a' + rounds)))})
                    .empty());
  }
  EXPECT_EQ(rounds, Verification::kMaxOpinions - 1);
  const std::vector<EvaluationResult> results = v.Results(TrialSpec{});
  EXPECT_EQ(results[0].status, EvalStatus::kUnstable);
  EXPECT_NE(results[0].reason.find("trial 0"), std::string::npos);
}

v1::Hello Hello(const std::string& id, uint32_t version = kProtocolVersion, uint32_t capacity = 2) {
  v1::Hello hello;
  hello.set_worker_id(id);
  hello.set_protocol_version(version);
  hello.set_capacity(capacity);
  hello.set_threads(1);
  return hello;
}

TEST(PeerRegistry, HellosAreCheckedAndBannedWorkersRefused) {
  PeerRegistry peers;
  EXPECT_FALSE(peers.CheckHello(Hello("w")));
  const auto old = peers.CheckHello(Hello("w", kProtocolVersion + 1));
  ASSERT_TRUE(old);
  EXPECT_EQ(old->code, v1::Error::WRONG_VERSION);
  EXPECT_NE(old->reason.find(std::to_string(kProtocolVersion + 1)), std::string::npos);
  const auto greedy = peers.CheckHello(Hello("w", kProtocolVersion, 100001));
  ASSERT_TRUE(greedy);
  EXPECT_NE(greedy->reason.find("capacity 100001"), std::string::npos);
  EXPECT_EQ(peers.Strike("w"), 1);
  EXPECT_FALSE(peers.banned("w"));
  EXPECT_FALSE(peers.CheckHello(Hello("w")));
  EXPECT_EQ(peers.Strike("w"), PeerRegistry::kStrikesToBan);
  EXPECT_TRUE(peers.banned("w"));
  EXPECT_TRUE(peers.CheckHello(Hello("w")));
  EXPECT_EQ(peers.suspects(), 1);
}

TEST(PeerRegistry, SilenceIsMeasuredFromTheLastMessage) {
  PeerRegistry peers;
  const SteadyTime t0 = SteadyTime{} + milliseconds(1000);
  EXPECT_TRUE(peers.Join("k1", "w1", 2, t0));
  EXPECT_TRUE(peers.Join("k2", "w1", 2, t0));  // the same worker id on a second connection
  EXPECT_FALSE(peers.Join("k2", "w1", 2, t0));
  peers.Heard("k2", t0 + milliseconds(4000));
  EXPECT_TRUE(peers.Silent(t0 + milliseconds(5000), milliseconds(5000)).empty());
  const auto silent = peers.Silent(t0 + milliseconds(5500), milliseconds(5000));
  ASSERT_EQ(silent.size(), 1u);
  EXPECT_EQ(silent[0].first, "k1");
  EXPECT_DOUBLE_EQ(silent[0].second, 5.5);
  EXPECT_EQ(peers.KeysOf("w1"), (std::vector<WorkerKey>{"k1", "k2"}));
  peers.Remove("k1");
  EXPECT_EQ(peers.KeysOf("w1"), (std::vector<WorkerKey>{"k2"}));
}

TEST(PhysicsCheck, TheCalibrationSetIsValidAndFixedForRandomSimConfigs) {
  Rng rng(21);
  for (int round = 0; round < 100; ++round) {
    SimConfig sim;
    sim.max_modules = static_cast<int>(rng.UniformInt(1, 40));
    sim.trials.count = static_cast<int>(rng.UniformInt(1, 8));
    sim.controller.Get<DirectiveSpec>().max_amplitude_steps =
        static_cast<int>(rng.UniformInt(1, 8));
    const std::vector<CalibrationItem> items = CalibrationSet(sim);
    ASSERT_EQ(items.size(), sim.trials.count > 1 ? 6u : 3u);
    for (const CalibrationItem& item : items) {
      EXPECT_TRUE(CheckGenome(item.genome, sim.Limits(), sim.controller).ok()) << "round " << round;
      EXPECT_LT(item.trial, sim.trials.count);
    }
    const std::vector<CalibrationItem> again = CalibrationSet(sim);
    for (size_t i = 0; i < items.size(); ++i)
      EXPECT_EQ(again[i].genome, items[i].genome);
  }
}

TEST(PhysicsCheck, TheFirstResultsAreTheReferenceAndOneBitIsADifference) {
  SimConfig sim;
  PhysicsCheck check(sim);
  v1::TaskBatch batch;
  check.AddTasks(&batch);
  ASSERT_EQ(static_cast<size_t>(batch.tasks_size()), check.size());
  EXPECT_TRUE(PhysicsCheck::IsCalibrationTask(batch.tasks(0).task_id()));
  EXPECT_FALSE(PhysicsCheck::IsCalibrationTask(PhysicsCheck::kFirstTaskId - 1));
  std::vector<EvaluationResult> first;
  for (size_t i = 0; i < check.size(); ++i)
    first.push_back(Ok(1.5 + static_cast<double>(i), "a"));
  EXPECT_EQ(check.Judge(first).verdict, PhysicsCheck::Verdict::kReference);
  std::vector<EvaluationResult> same = first;
  for (EvaluationResult& r : same)
    r.worker = "b";  // who and how long do not count
  same[0].wall_ms = 99;
  EXPECT_EQ(check.Judge(same).verdict, PhysicsCheck::Verdict::kSame);
  std::vector<EvaluationResult> other = first;
  other[1].fitness = std::nextafter(other[1].fitness, 10.0);
  const PhysicsCheck::Judgement judgement = check.Judge(other);
  EXPECT_EQ(judgement.verdict, PhysicsCheck::Verdict::kOther);
  EXPECT_NE(judgement.difference.find("calibration item 1"), std::string::npos)
      << judgement.difference;
  EXPECT_NE(judgement.difference.find("0x1.4000000000001p+1"), std::string::npos)
      << judgement.difference;
  EXPECT_EQ(judgement.difference.find("item 0"), std::string::npos);
  // A stored reference replaces the set and the reference.
  PhysicsCheck resumed(sim);
  resumed.set_reference(*check.reference());
  EXPECT_EQ(resumed.Judge(other).verdict, PhysicsCheck::Verdict::kOther);
}

}  // namespace
}  // namespace molecube
