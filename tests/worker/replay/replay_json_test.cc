// The replay JSON the dashboard draws: a tilted trial's replay carries the
// turn molecube-view draws it with (worker/sim/replay/upright_frame.h), under which
// the simulator's gravity points straight down and the ground has the
// trial's slope; a flat one carries the identity. BUILD's carries its goal
// slots and, in each frame, the blocks placed.
#include "worker/sim/replay/replay_json.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/directive.h"
#include "common/genome_file.h"
#include "common/tasks/build_spec.h"
#include "common/trials.h"
#include "worker/sim/bullet_eigen.h"
#include "worker/sim/replay/upright_frame.h"
#include "worker/sim/world_settings.h"

namespace molecube::replay {
namespace {

Recording ShortWalk(const SimConfig& config) {
  const Genome walker =
      LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/walker.pbtxt", 30);
  return Record(walker, config, 0);
}

SimConfig Short() {
  SimConfig config;
  config.rest_s = 0.1;
  config.motion_s = 0.2;
  return config;
}

// The JSON's upright_from_world as a transform, as the dashboard reads it.
Eigen::Isometry3d UprightOf(const nlohmann::json& replay) {
  const nlohmann::json& u = replay.at("upright_from_world");
  const std::vector<double> q = u.at("quaternion"), p = u.at("translation_m");
  Eigen::Isometry3d upright = Eigen::Isometry3d::Identity();
  upright.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
  upright.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return upright;
}

TEST(ReplayJson, ATiltedGroundsReplayCarriesTheTurnThatDrawsItAsASlope) {
  SimConfig config = Short();
  config.ground_tilt_deg = 12;
  config.ground_tilt_azimuth_deg = 250;
  const Recording recording = ShortWalk(config);
  const nlohmann::json replay = ReplayJson(recording, 30);
  const Eigen::Isometry3d upright = UprightOf(replay);
  // The one function molecube-view draws with.
  EXPECT_TRUE(upright.isApprox(UprightFromWorld(recording), 1e-12));
  const Eigen::Vector3d down = upright.linear() * sim::ToEigen(sim::Gravity(config)).normalized();
  EXPECT_NEAR((down - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-6);
  const Eigen::Vector3d normal = upright.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(normal.z()) * 180 / std::numbers::pi, 12, 1e-4);
  EXPECT_NEAR(std::atan2(normal.y(), normal.x()) * 180 / std::numbers::pi + 360, 250, 1e-2);
  EXPECT_EQ(replay.at("upright_from_world").at("ground_tilt_deg"), 12.0);
  EXPECT_EQ(replay.at("trial"), 0);
}

TEST(ReplayJson, AFlatGroundsReplayCarriesTheIdentity) {
  const nlohmann::json replay = ReplayJson(ShortWalk(Short()), 30);
  EXPECT_TRUE(UprightOf(replay).isApprox(Eigen::Isometry3d::Identity(), 0));
}

TEST(ReplayJson, ABuildReplayCarriesItsSlotsAndTheBlocksPlacedInEachFrame) {
  SimConfig config = Short();
  config.task = TaskChoice::Of(BuildSpec{});
  config.connectors.enabled = true;
  // Three still molecubes in a row: they place nothing.
  Gene still = SineGene({{0, 0, 0}, {0, 0, 0}});
  still.push_back(0);  // the latch window: from the first latch step, none long
  still.push_back(0);
  Genome chain;
  for (int i = 0; i < 3; ++i)
    chain.modules.push_back(
        Module{ModuleType::kMolecube, 0, static_cast<uint8_t>(i < 2 ? 1 << kFront : 0), still});
  const Recording recording = Record(chain, config, 0);
  const nlohmann::json replay = ReplayJson(recording, 30);
  const double unit = replay.at("pose_unit_m"), s = config.module_size_m;
  const nlohmann::json& slots = replay.at("scene").at("slots");
  ASSERT_EQ(slots.size(), 1U);
  // Beside the block (side_modules, 2, to its right), as the block started.
  const nlohmann::json& block = replay.at("frames").back().at("boxes").at(0);
  const nlohmann::json& slot = slots.at(0).at("pose");
  EXPECT_NEAR(slot.at(0).get<double>() * unit, block.at(0).get<double>() * unit + 2 * s, 2e-4);
  EXPECT_NEAR(slot.at(1).get<double>() * unit, block.at(1).get<double>() * unit, 2e-4);
  EXPECT_NEAR(slots.at(0).at("size").at(0).get<double>() * unit, s, 1e-4);
  for (const nlohmann::json& frame : replay.at("frames"))
    EXPECT_EQ(frame.at("placed"), nlohmann::json::array());
  // A block the task counts as placed from half way on is placed in every
  // frame drawn from then, and in none before.
  Recording placing = recording;
  const size_t half = placing.frames.size() / 2;
  for (size_t f = half; f < placing.frames.size(); ++f)
    placing.frames[f].placed_boxes = {0};
  const double placed_from = placing.Seconds(static_cast<int>(half));
  int frames_placed = 0;
  const nlohmann::json placing_replay = ReplayJson(placing, 30);
  for (const nlohmann::json& frame : placing_replay.at("frames")) {
    const bool placed = frame.at("t").get<double>() >= placed_from - 1e-9;
    EXPECT_EQ(frame.at("placed"), placed ? nlohmann::json::array({0}) : nlohmann::json::array())
        << "at " << frame.at("t");
    frames_placed += placed ? 1 : 0;
  }
  EXPECT_GT(frames_placed, 0);
  // A task without slots writes neither.
  const nlohmann::json walk = ReplayJson(ShortWalk(Short()), 30);
  EXPECT_FALSE(walk.at("scene").contains("slots"));
  EXPECT_FALSE(walk.at("frames").back().contains("placed"));
}

}  // namespace
}  // namespace molecube::replay
