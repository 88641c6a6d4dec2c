// Robust fitness: a trial's perturbation depends on (seed, trial) alone and
// stays in its configured range, trial 0 is the nominal physics, and the
// trials' results aggregate by the documented rules.
#include "common/trials.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "common/config.h"
#include "common/genome_file.h"
#include "common/physics_version.h"
#include "common/rng.h"
#include "common/text_format.h"

namespace molecube {
namespace {

SimConfig Robust(int count = 8) {
  SimConfig c;
  c.trials.count = count;
  c.trials.seed = 77;
  c.trials.friction_range = 0.1;
  c.trials.torque_range = 0.2;
  c.trials.mass_range = 0.05;
  c.trials.tilt_deg = 2;
  c.trials.rest_angle_deg = 4;
  return c;
}

void ExpectSame(const TrialPerturbation& a, const TrialPerturbation& b) {
  EXPECT_EQ(a.trial, b.trial);
  EXPECT_EQ(a.friction_scale, b.friction_scale);
  EXPECT_EQ(a.torque_scale, b.torque_scale);
  EXPECT_EQ(a.tilt_deg, b.tilt_deg);
  EXPECT_EQ(a.tilt_azimuth_deg, b.tilt_azimuth_deg);
  EXPECT_EQ(a.mass_scales, b.mass_scales);
  EXPECT_EQ(a.rest_angles_rad, b.rest_angles_rad);
}

TEST(Trials, TrialZeroIsTheNominalPhysics) {
  const SimConfig c = Robust();
  const TrialPerturbation p = DrawTrial(c, 0);
  EXPECT_EQ(p.friction_scale, 1.0);
  EXPECT_EQ(p.torque_scale, 1.0);
  EXPECT_EQ(p.tilt_deg, 0.0);
  EXPECT_EQ(p.mass_scales, std::vector<double>(30, 1.0));
  EXPECT_EQ(p.rest_angles_rad, std::vector<double>(30, 0.0));
  EXPECT_EQ(TrialConfig(c, p), c);
}

TEST(Trials, ADrawIsAFunctionOfSeedAndTrialOnly) {
  const SimConfig c = Robust();
  for (int k = 1; k < c.trials.count; ++k)
    ExpectSame(DrawTrial(c, k), DrawTrial(c, k));
  // Other seeds and other trials draw otherwise.
  SimConfig other = c;
  other.trials.seed = 78;
  EXPECT_NE(DrawTrial(c, 1).friction_scale, DrawTrial(other, 1).friction_scale);
  EXPECT_NE(DrawTrial(c, 1).friction_scale, DrawTrial(c, 2).friction_scale);
  // The count does not move a trial's draw: a run with more trials keeps
  // the first ones.
  ExpectSame(DrawTrial(c, 3), DrawTrial(Robust(20), 3));
}

TEST(Trials, ARangeScalesItsOwnDrawsOnly) {
  SimConfig narrow = Robust();
  narrow.trials.friction_range = 0.01;
  for (int k = 1; k < 8; ++k) {
    const TrialPerturbation a = DrawTrial(Robust(), k), b = DrawTrial(narrow, k);
    EXPECT_NEAR((a.friction_scale - 1) / 0.1, (b.friction_scale - 1) / 0.01, 1e-12);
    EXPECT_EQ(a.torque_scale, b.torque_scale);
    EXPECT_EQ(a.mass_scales, b.mass_scales);
    EXPECT_EQ(a.rest_angles_rad, b.rest_angles_rad);
  }
}

TEST(Trials, RandomSpecsDrawWithinTheirRanges) {
  Rng rng(2026);
  for (int n = 0; n < 200; ++n) {
    SimConfig c;
    c.trials.count = 64;
    c.trials.seed = rng.NextU64();
    c.trials.friction_range = 0.5 * rng.UniformReal();
    c.trials.torque_range = 0.5 * rng.UniformReal();
    c.trials.mass_range = 0.5 * rng.UniformReal();
    c.trials.tilt_deg = 10 * rng.UniformReal();
    c.trials.rest_angle_deg = 20 * rng.UniformReal();
    ASSERT_EQ(SimConfigError(c), "");
    const int k = static_cast<int>(rng.UniformInt(1, 63));
    const TrialPerturbation p = DrawTrial(c, k);
    EXPECT_LE(std::abs(p.friction_scale - 1), c.trials.friction_range);
    EXPECT_LE(std::abs(p.torque_scale - 1), c.trials.torque_range);
    EXPECT_GE(p.tilt_deg, 0);
    EXPECT_LE(p.tilt_deg, c.trials.tilt_deg);
    for (double m : p.mass_scales)
      EXPECT_LE(std::abs(m - 1), c.trials.mass_range);
    for (double a : p.rest_angles_rad)
      EXPECT_LE(std::abs(a) * 180 / M_PI, c.trials.rest_angle_deg + 1e-12);
    const SimConfig t = TrialConfig(c, p);
    EXPECT_EQ(t.friction, c.friction * p.friction_scale);
    EXPECT_EQ(t.motor_max_torque_nm, c.motor_max_torque_nm * p.torque_scale);
    EXPECT_NEAR(t.ground_tilt_deg, p.tilt_deg, 1e-9);  // on flat ground, the drawn slope
    EXPECT_EQ(SimConfigError(t), "");
  }
}

TEST(Trials, SlopesAddAsGradients) {
  SimConfig c = Robust();
  c.ground_tilt_deg = 3;
  c.ground_tilt_azimuth_deg = 90;
  TrialPerturbation p = DrawTrial(c, 1);
  p.tilt_deg = 3;
  p.tilt_azimuth_deg = 90;  // the same way: twice the gradient
  SimConfig t = TrialConfig(c, p);
  EXPECT_NEAR(std::tan(t.ground_tilt_deg * M_PI / 180), 2 * std::tan(3 * M_PI / 180), 1e-12);
  EXPECT_NEAR(t.ground_tilt_azimuth_deg, 90, 1e-9);
  p.tilt_azimuth_deg = -90;  // the opposite way: flat
  t = TrialConfig(c, p);
  EXPECT_NEAR(t.ground_tilt_deg, 0, 1e-9);
}

EvaluationResult Ok(double fitness, uint32_t steps = 10) {
  EvaluationResult r;
  r.status = EvalStatus::kOk;
  r.fitness = fitness;
  r.steps = steps;
  r.metrics = {{"dx_modules", fitness}};
  return r;
}

TEST(Trials, AggregatesByMeanMinOrQuantile) {
  TrialSpec spec;
  spec.count = 4;
  const std::vector<EvaluationResult> trials{Ok(4), Ok(1), Ok(3), Ok(2)};
  EvaluationResult r = AggregateTrials(trials, spec);
  EXPECT_EQ(r.status, EvalStatus::kOk);
  EXPECT_EQ(r.fitness, 2.5);
  EXPECT_EQ(r.steps, 40u);
  EXPECT_EQ(*r.FindMetric("dx_modules"), 4);  // the nominal trial's
  ASSERT_EQ(r.trials.size(), 4u);
  EXPECT_EQ(r.trials[1].fitness, 1);
  EXPECT_DOUBLE_EQ(TrialSpread(r), std::sqrt(1.25));
  spec.aggregate = TrialAggregate::kMin;
  EXPECT_EQ(AggregateTrials(trials, spec).fitness, 1);
  spec.aggregate = TrialAggregate::kQuantile;
  spec.quantile = 0.5;
  EXPECT_EQ(AggregateTrials(trials, spec).fitness, 2.5);
  spec.quantile = 0.25;  // between the sorted 1, 2, 3, 4 at 0.75
  EXPECT_EQ(AggregateTrials(trials, spec).fitness, 1.75);
  spec.quantile = 1;
  EXPECT_EQ(AggregateTrials(trials, spec).fitness, 4);
}

TEST(Trials, OneBadTrialMakesTheEvaluationBad) {
  TrialSpec spec;
  spec.count = 3;
  EvaluationResult unstable;
  unstable.status = EvalStatus::kUnstable;
  unstable.reason = "step 7: too fast";
  EvaluationResult invalid;
  invalid.status = EvalStatus::kInvalid;
  invalid.reason = "no body";
  EvaluationResult r = AggregateTrials({Ok(5), unstable, Ok(6)}, spec);
  EXPECT_EQ(r.status, EvalStatus::kUnstable);
  EXPECT_EQ(r.fitness, 0);
  EXPECT_EQ(r.reason, "trial 1: step 7: too fast");
  EXPECT_EQ(TrialSpread(r), 0);
  r = AggregateTrials({Ok(5), unstable, invalid}, spec);
  EXPECT_EQ(r.status, EvalStatus::kInvalid);
  EXPECT_EQ(r.reason, "trial 2: no body");
}

TEST(Trials, OneTrialIsItsOwnResult) {
  EvaluationResult only = Ok(1.0 / 3);
  only.reason = "";
  only.worker = "w:1";
  const EvaluationResult r = AggregateTrials({only}, TrialSpec{});
  EXPECT_TRUE(r.SameOutcome(only));
  EXPECT_EQ(r.worker, "w:1");
  EXPECT_EQ(r.trials.size(), 1u);
}

TEST(TrialsDeathTest, TooFewTrialResultsAreABrokenInvariant) {
  TrialSpec spec;
  spec.count = 3;
  EXPECT_DEATH(AggregateTrials({Ok(1), Ok(2)}, spec),
               "check failed.*2 trial result\\(s\\) for 3 trials");
}

TEST(Trials, ACreatureFileCarriesItsConfigAndFitness) {
  const std::string dir = ::testing::TempDir();
  const Genome genome =
      LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/walker.pbtxt", 30);
  SimConfig config = Robust(3);
  config.max_modules = 12;
  EvaluationResult stored = AggregateTrials({Ok(1.0 / 3), Ok(0.1), Ok(-0.7)}, config.trials);
  const std::string path = dir + "/creature.pbtxt";
  {
    std::ofstream out(path);
    out << "# a comment first, as report writes it\n"
        << CreatureToText(genome, config, stored, /*physics_version=*/7);
  }
  const CreatureFile file = LoadCreatureFile(path, 30);
  EXPECT_EQ(file.genome, genome);
  ASSERT_TRUE(file.sim_config);
  EXPECT_EQ(*file.sim_config, config);
  EXPECT_EQ(file.fitness, stored.fitness);
  EXPECT_EQ(file.trial_fitness, (std::vector<double>{1.0 / 3, 0.1, -0.7}));
  // The physics version it was made under, named when a replay misses it;
  // a file from before the stamps reads as version 1.
  EXPECT_EQ(file.physics_version, 7);
  EXPECT_NE(StoredFitnessMismatch(file.physics_version).find("physics version 7"),
            std::string::npos);
  EXPECT_EQ(StoredFitnessMismatch(kPhysicsVersion).find("physics version"), std::string::npos);
  {
    std::string text = CreatureToText(genome, config, stored, 7);
    text.erase(text.find("physics_version: 7"), std::string("physics_version: 7").size());
    std::ofstream out(path);
    out << text;
  }
  EXPECT_EQ(LoadCreatureFile(path, 30).physics_version, 1);
  // A plain genome file has no config.
  EXPECT_FALSE(
      LoadCreatureFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/walker.pbtxt", 30).sim_config);
  // A bad config inside is named with the file.
  {
    std::ofstream out(path);
    out << "genome { body: [0] } sim_config { trials { count: 2 } }";
  }
  try {
    LoadCreatureFile(path, 30);
    FAIL() << "a bad sim config in a creature file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("creature.pbtxt (sim_config): trials.count = 2"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace molecube
