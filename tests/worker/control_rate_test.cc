// The controller's clock (SimConfig::control): its ticks fall at k / rate_hz
// of each phase whatever the physics step, so halving or quartering
// time_step_s moves no tick, and an open-loop controller (SINE, or CPG
// without feedback) gives the same targets bit for bit. And what a
// controller reads as a joint's velocity: its encoder's, the angle's change
// over the last control period.
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "common/controllers/cpg_genes.h"
#include "common/random_creature.h"
#include "worker/sim/controller.h"
#include "worker/sim/simulator.h"

namespace molecube::sim {
namespace {

// What the registered controller of one type was asked, tick by tick.
struct Tape {
  std::vector<double> times;
  std::vector<std::vector<double>> targets;
  std::vector<std::vector<double>> angles, velocities;  // as the sensors read them
};

// Wraps the runtime of `type` so that each tick is written to the tape; the
// original runtime comes back when it goes.
class Recording {
 public:
  Recording(std::string type, ControllerFactory original, Tape* tape)
      : type_(type), original_(original) {
    RegisterControllerRuntime(
        type, [original, tape](const Genome& genome, const CreatureLayout& layout,
                               const SimConfig& config) {
          struct Recorder final : Controller {
            std::unique_ptr<Controller> inner;
            Tape* tape = nullptr;
            void Targets(const Sensors& sensors, std::span<double> targets) override {
              inner->Targets(sensors, targets);
              tape->times.push_back(sensors.time_s());
              tape->targets.emplace_back(targets.begin(), targets.end());
              std::vector<double> angles, velocities;
              for (size_t j = 0; j < targets.size(); ++j) {
                angles.push_back(sensors.JointAngle(static_cast<int>(j)));
                velocities.push_back(sensors.JointVelocity(static_cast<int>(j)));
              }
              tape->angles.push_back(angles);
              tape->velocities.push_back(velocities);
            }
          };
          auto recorder = std::make_unique<Recorder>();
          recorder->inner = original(genome, layout, config);
          recorder->tape = tape;
          return std::unique_ptr<Controller>(std::move(recorder));
        });
  }
  ~Recording() { RegisterControllerRuntime(type_, original_); }

 private:
  std::string type_;
  ControllerFactory original_;
};

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The tape of one evaluation at the default step divided by `divisor`.
Tape Record(const Genome& genome, SimConfig config, int divisor, ControllerFactory runtime) {
  config.time_step_s /= divisor;
  Tape tape;
  {
    Recording recording(config.controller.kind(), runtime, &tape);
    const EvaluationResult r = Evaluate(genome, config);
    EXPECT_EQ(r.status, EvalStatus::kOk) << r.reason;
  }
  return tape;
}

SimConfig ShortRun(const std::string& controller) {
  SimConfig config;
  config.controller = ControllerOfName(controller);
  config.rest_s = 0.5;
  config.motion_s = 2;
  return config;
}

// Random creatures of the controller, with `edit` applied to each gene.
std::vector<Genome> Creatures(const SimConfig& config, int count, uint64_t seed,
                              void (*edit)(Gene&) = nullptr) {
  RandomCreatureOptions options;
  options.limits = {4, 10, 4};
  options.controller = config.controller;
  options.passive_fraction = 0.2;
  Rng rng(seed);
  std::vector<Genome> genomes;
  for (int i = 0; i < count; ++i) {
    Genome g = RandomCreature(4 + i % 7, options, rng);
    for (Module& m : g.modules)
      if (edit != nullptr && m.type == ModuleType::kMolecube)
        edit(m.gene);
    genomes.push_back(g);
  }
  return genomes;
}

// The runtime the registry holds for the controller (worker/sim/controller.h).
ControllerFactory Runtime(const std::string& name) {
  return *FindControllerRuntime(name);
}

TEST(ControlRate, TicksStayPutWhenThePhysicsStepIsHalvedOrQuartered) {
  const SimConfig config = ShortRun("NEURAL");
  // NEURAL is closed loop: its targets differ, its ticks must not.
  for (const Genome& genome : Creatures(config, 4, 11)) {
    const Tape base = Record(genome, config, 1, Runtime("NEURAL"));
    ASSERT_EQ(base.times.size(), 120u);  // 2 s at 60 Hz
    for (int k = 0; k < 120; ++k)
      ASSERT_EQ(base.times[k], k * (1.0 / 60)) << "tick " << k;
    for (int divisor : {2, 4}) {
      const Tape finer = Record(genome, config, divisor, Runtime("NEURAL"));
      EXPECT_TRUE(SameBits(base.times, finer.times)) << "time_step_s / " << divisor;
    }
  }
}

TEST(ControlRate, OpenLoopTargetsAreTheSameBitForBitAtAFinerStep) {
  const SimConfig sine = ShortRun("SINE");
  // CPG without feedback is open loop too: it integrates at the control
  // rate, so its phases see the same steps.
  const SimConfig cpg = ShortRun("CPG");
  auto no_feedback = [](Gene& gene) {
    gene.set(kCpgFeedback, 0);
  };
  for (const auto& [config, genomes] : {std::pair{sine, Creatures(sine, 5, 21)},
                                        std::pair{cpg, Creatures(cpg, 5, 22, no_feedback)}}) {
    for (const Genome& genome : genomes) {
      const Tape base = Record(genome, config, 1, Runtime(config.controller.kind()));
      for (int divisor : {2, 4}) {
        const Tape finer = Record(genome, config, divisor, Runtime(config.controller.kind()));
        ASSERT_EQ(base.targets.size(), finer.targets.size());
        for (size_t k = 0; k < base.targets.size(); ++k)
          ASSERT_TRUE(SameBits(base.targets[k], finer.targets[k]))
              << "controller " << config.controller.kind() << ", time_step_s / " << divisor
              << ", tick " << k;
      }
    }
  }
}

// The instantaneous velocity jumps at every impact, and which side of one a
// tick samples depends on the physics step: NEURAL's evolved gaits did not
// converge in the step until the controller read the encoder's velocity.
TEST(ControlRate, AJointsVelocityIsItsAnglesChangeOverTheLastPeriod) {
  for (const std::string type : {"NEURAL", "SINE"}) {
    const SimConfig config = ShortRun(type);
    for (const Genome& genome : Creatures(config, 4, 41)) {
      for (int divisor : {1, 4}) {
        const Tape tape = Record(genome, config, divisor, Runtime(type));
        ASSERT_EQ(tape.times.size(), 120u);
        double largest = 0;
        for (size_t k = 1; k < tape.times.size(); ++k) {
          for (size_t j = 0; j < tape.angles[k].size(); ++j) {
            const double expected =
                std::remainder(tape.angles[k][j] - tape.angles[k - 1][j], 2 * M_PI) * 60;
            EXPECT_NEAR(tape.velocities[k][j], expected, 1e-9 * (1 + std::abs(expected)))
                << "tick " << k << ", joint " << j << ", time_step_s / " << divisor;
            largest = std::max(largest, std::abs(expected));
          }
        }
        EXPECT_GT(largest, 0.1) << "the creatures move";
      }
    }
  }
}

TEST(ControlRate, ASlowerRateTicksLessOftenAndHoldsBetweenTicks) {
  SimConfig config = ShortRun("SINE");
  config.control.rate_hz = 20;
  const Genome genome = Creatures(config, 1, 31).front();
  const Tape tape = Record(genome, config, 1, Runtime("SINE"));
  ASSERT_EQ(tape.times.size(), 40u);  // 2 s at 20 Hz
  EXPECT_EQ(tape.times[1], 1 / 20.0);
}

TEST(ControlRate, AStepThatDoesNotDivideThePeriodIsRefusedByName) {
  SimConfig config;
  config.time_step_s = 0.007;
  EXPECT_NE(SimConfigError(config).find("does not divide the control period"), std::string::npos)
      << SimConfigError(config);
  config = SimConfig{};
  config.control.rate_hz = 0.5;
  EXPECT_NE(SimConfigError(config).find("control.rate_hz = 0.5"), std::string::npos)
      << SimConfigError(config);
  config = SimConfig{};
  config.time_step_s = 1.0 / 240;
  EXPECT_EQ(SimConfigError(config), "");
  EXPECT_EQ(config.StepsPerTick(), 4);
}

}  // namespace
}  // namespace molecube::sim
