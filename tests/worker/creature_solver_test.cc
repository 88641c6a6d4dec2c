// CreatureSolver's inner loop against Bullet's own: creatures stepped with
// each, the same motor commands, must stay bitwise equal at every step.
#include "worker/sim/creature_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/genome_file.h"
#include "common/random_creature.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/creature_world.h"

namespace molecube::sim {
namespace {

Genome Example(const std::string& name) {
  return LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/" + name + ".pbtxt", 30);
}

// Steps both worlds with one command per joint and step (hold at rest,
// then a sine of its own phase per joint), comparing every group's pose.
void ExpectSameTrajectory(const Genome& genome, const std::string& name) {
  const SimConfig config;
  const CreatureLayout layout = BuildLayout(genome, config, 0.001);
  std::unique_ptr<CreatureWorld> ours = BuildRigidGroupWorld(layout, config);
  std::unique_ptr<CreatureWorld> bullet = BuildRigidGroupWorldWithBulletSolver(layout, config);
  for (int step = 0; step < 900; ++step) {
    for (size_t j = 0; j < layout.joints.size(); ++j) {
      const double target =
          step < 300 ? -10.0 * ours->JointAngle(static_cast<int>(j))
                     : 4.0 * std::sin(0.05 * (step - 300) + static_cast<double>(j));
      ours->SetMotorTarget(static_cast<int>(j), target);
      bullet->SetMotorTarget(static_cast<int>(j), target);
    }
    ours->Step();
    bullet->Step();
    for (int g = 0; g < layout.group_count; ++g) {
      const GroupState a = ours->Group(g), b = bullet->Group(g);
      ASSERT_TRUE(a.com == b.com && a.linear_velocity == b.linear_velocity &&
                  a.pose.matrix() == b.pose.matrix())
          << name << ": group " << g << " differs at step " << step;
    }
  }
}

TEST(CreatureSolver, StepsBitwiseAsBulletsOwnLoop) {
  ExpectSameTrajectory(Example("walker"), "walker");
  ExpectSameTrajectory(Example("limits"), "limits");
  RandomCreatureOptions options;
  Rng rng(17);
  for (int modules : {8, 16, 30}) {
    ExpectSameTrajectory(RandomCreature(modules, options, rng), std::to_string(modules) + " modules");
  }
}

}  // namespace
}  // namespace molecube::sim
