// A task made of stages (worker/sim/stage_track.h), on scripted progress:
// the stages advance in order and never skip, the fitness is the completed
// stages' weights plus the current one's progress, continuous where one
// stage ends and the next begins, and a one-stage task of weight 1 is its
// measure to the bit.
#include "worker/sim/stage_track.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "common/rng.h"

namespace molecube::sim {
namespace {

std::vector<StageSpec> RandomStages(Rng& rng) {
  std::vector<StageSpec> stages(static_cast<size_t>(rng.UniformInt(1, 6)));
  for (StageSpec& stage : stages) {
    stage.kind = "ANY";
    stage.weight = 0.1 + 10 * rng.UniformReal();
  }
  return stages;
}

TEST(StageTrack, StagesAdvanceInOrderOneAtATimeAndTheFitnessIsTheirSum) {
  Rng rng(20261224);
  for (int run = 0; run < 200; ++run) {
    const std::vector<StageSpec> stages = RandomStages(rng);
    StageTrack track(stages);
    double completed = 0, best = 0;
    for (int step = 0; step < 300; ++step) {
      const int before = track.current();
      const bool open = track.open();
      const double progress = open ? 20 * rng.UniformReal() - 10 : 1.4 * rng.UniformReal() - 0.2;
      const bool ended = rng.UniformReal() < 0.05;
      track.Observe(progress, ended);
      // Never more than one stage a step, and never past the open one.
      ASSERT_GE(track.current(), before);
      ASSERT_LE(track.current(), before + 1);
      ASSERT_LT(track.current(), static_cast<int>(stages.size()));
      if (open) {
        ASSERT_EQ(track.current(), before);  // the open stage never ends
        EXPECT_EQ(track.Fitness(progress), completed + stages.back().weight * progress);
        continue;
      }
      best = std::max(best, std::clamp(progress, 0.0, 1.0));
      if (track.current() > before) {
        completed += stages[static_cast<size_t>(before)].weight;
        best = 0;
      }
      const double current = track.open() ? 0.0 : best;
      EXPECT_NEAR(track.Fitness(0.0),
                  completed + stages[static_cast<size_t>(track.current())].weight * current, 1e-12);
    }
  }
}

TEST(StageTrack, TheFitnessIsContinuousWhereAStageEnds) {
  // A stage ends when its share reaches 1 (each kind's share is the way to
  // its goal). At that step the fitness is the one the stage would give at
  // a share of 1 had it not ended, and it never falls while stages close.
  Rng rng(7);
  for (int run = 0; run < 200; ++run) {
    const std::vector<StageSpec> stages = RandomStages(rng);
    StageTrack track(stages);
    double share = 0;
    while (!track.open()) {
      share = std::min(1.0, share + 0.3 * rng.UniformReal());
      const double before = track.Fitness(0.0);
      StageTrack not_ended = track;
      not_ended.Observe(share, false);
      const int stage = track.current();
      track.Observe(share, share >= 1);
      EXPECT_GE(track.Fitness(0.0), before);
      if (track.current() != stage) {
        EXPECT_NEAR(track.Fitness(0.0), not_ended.Fitness(0.0), 1e-12) << "stage " << stage;
        share = 0;
      }
    }
  }
}

TEST(StageTrack, OneOpenStageOfWeightOneIsItsMeasureToTheBit) {
  Rng rng(3);
  StageTrack track({{"ANY", 1.0, 1.0}});
  ASSERT_TRUE(track.open());
  std::vector<double> measures = {0.0, -0.0, std::numeric_limits<double>::denorm_min(), -1e300};
  for (int i = 0; i < 1000; ++i)
    measures.push_back((rng.UniformReal() - 0.5) * std::pow(10.0, 8 * rng.UniformReal() - 4));
  for (const double measure : measures) {
    track.Observe(measure, true);
    EXPECT_EQ(std::bit_cast<uint64_t>(track.Fitness(measure)), std::bit_cast<uint64_t>(measure))
        << measure;
  }
}

}  // namespace
}  // namespace molecube::sim
