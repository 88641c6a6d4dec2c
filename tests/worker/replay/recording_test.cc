// The viewer's running score comes from the task itself (Task::ScoreSoFar),
// so it cannot drift from the fitness: for random creatures under every
// task, it is 0 while the creature rests and the trial's fitness, bit for
// bit, at the last frame.
#include "worker/sim/replay/recording.h"

#include <gtest/gtest.h>

#include "common/random_creature.h"
#include "common/rng.h"

namespace molecube::replay {
namespace {

class RecordingScore : public ::testing::TestWithParam<std::string> {};

TEST_P(RecordingScore, IsZeroAtRestAndTheFitnessAtTheEnd) {
  SimConfig config;
  config.rest_s = 0.5;
  config.motion_s = 2.0;
  config.task = TaskOfName(GetParam());
  config.trials.count = 2;  // trial 1 perturbed: TARGET's bearing and the slope change
  config.trials.friction_range = 0.05;
  config.trials.tilt_deg = 1;
  RandomCreatureOptions options;
  options.limits.min_modules = 3;
  options.limits.max_modules = 8;
  Rng rng(20261224);
  int scored = 0;
  for (int i = 0; i < 6; ++i) {
    const Genome genome = RandomCreature(options, rng);
    const int trial = i % 2;
    const Recording recording = Record(genome, config, trial);
    if (recording.result.status != EvalStatus::kOk)
      continue;
    ++scored;
    const int rest = config.RestSteps();
    ASSERT_EQ(static_cast<int>(recording.frames.size()), config.RestSteps() + config.MotionSteps())
        << "creature " << i;
    for (int f = 0; f < rest; ++f)
      ASSERT_EQ(recording.FitnessSoFar(f), 0.0) << "creature " << i << ", frame " << f;
    EXPECT_EQ(recording.FitnessSoFar(static_cast<int>(recording.frames.size()) - 1),
              recording.result.fitness)
        << "creature " << i << ", trial " << trial;
  }
  EXPECT_GE(scored, 4) << "too few stable creatures to check";
}

// Every built-in task (Tasks.EveryBuiltInTaskIsRegistered keeps the list
// whole).
INSTANTIATE_TEST_SUITE_P(EveryTask, RecordingScore,
                         ::testing::Values("LOCOMOTION", "PUSH", "TARGET", "TERRAIN"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return p.param;
                         });

}  // namespace
}  // namespace molecube::replay
