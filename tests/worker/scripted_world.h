// A CreatureWorld for the tasks' unit tests (task_test.cc,
// build_task_test.cc): its bodies sit where the test puts them, with no
// physics; the welds and weld events are the ones the test writes.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "common/lattice.h"
#include "worker/sim/creature_world.h"

namespace molecube::sim {

// A world whose bodies sit where the test puts them: every group at
// `pose`, boxes where they were added until moved, and the welds and
// events the test writes.
class ScriptedWorld final : public CreatureWorld {
 public:
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::vector<BoxBody> boxes;
  std::vector<WeldEvent> events;
  std::vector<WeldState> welds;

  void SetMotorTarget(int, double) override {}
  double JointAngle(int) const override { return 0; }
  double JointVelocity(int) const override { return 0; }
  void Step() override {}
  GroupState Group(int) const override {
    return {pose.translation(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), pose};
  }
  std::vector<int> GroundContactPoints() const override { return {}; }
  int AddBox(const BoxBody& box) override {
    boxes.push_back(box);
    return static_cast<int>(boxes.size()) - 1;
  }
  int BoxCount() const override { return static_cast<int>(boxes.size()); }
  GroupState Box(int b) const override {
    const BoxBody& box = boxes[static_cast<size_t>(b)];
    return {box.pose.translation(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), box.pose};
  }
  Eigen::Vector3d BoxSize(int b) const override { return boxes[static_cast<size_t>(b)].size; }
  const std::vector<WeldEvent>& WeldEvents() const override { return events; }
  std::vector<WeldState> Welds() const override { return welds; }

  // Module 0's front face latches block b (a capture, and the weld held).
  void Latch(int b) {
    const FaceRef module{.module = 0, .face = kFront}, block{.block = b, .face = 0};
    events.push_back({.cause = WeldCause::kCapture, .latching = module, .other = block});
    welds.push_back({.latching = module, .other = block});
  }
  void Release() {
    for (const WeldState& w : welds)
      events.push_back({.cause = WeldCause::kRelease, .latching = w.latching, .other = w.other});
    welds.clear();
  }
};

}  // namespace molecube::sim
