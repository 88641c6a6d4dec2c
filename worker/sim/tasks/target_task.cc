#include "worker/sim/tasks/target_task.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "common/portable_math.h"
#include "worker/sim/stage_track.h"
#include "worker/sim/tasks/locomotion_task.h"

namespace molecube::sim {

namespace {

double HorizontalDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::sqrt((a.x() - b.x()) * (a.x() - b.x()) + (a.y() - b.y()) * (a.y() - b.y()));
}

class TargetTask final : public Task {
 public:
  TargetTask(const SimConfig& config, int trial) : config_(config), trial_(trial) {
    if (const std::vector<StageSpec>& stages = config.task.Get<TargetSpec>().stages;
        !stages.empty())
      stages_.emplace(stages);
  }

  void Begin(const CreatureLayout& layout, CreatureWorld& world) override {
    start_ = CentreOfMass(layout, world);
    target_ = TargetPoint(start_, config_.task.Get<TargetSpec>(), trial_, config_.module_size_m);
    stage_start_ = start_;
    begun_ = true;
  }

  // REACH_TARGET, the only stage kind: the distance to the target closed
  // since the stage began (module units), so that a stage starts at 0;
  // the first begins where the creature settled, so one open stage is the
  // task's own fitness. Closed, it ends within goal_modules of the target,
  // its share the way there.
  std::string Observe(const CreatureLayout& layout, const CreatureWorld& world) override {
    if (!stages_)
      return "";
    const double s = config_.module_size_m;
    const Eigen::Vector3d now = CentreOfMass(layout, world);
    const int before = stages_->current();
    if (stages_->open()) {
      stages_->Observe(TargetFitness(stage_start_, target_, now, s), false);
    } else {
      const double goal = stages_->stage().goal_modules * s;
      const double start = HorizontalDistance(target_, stage_start_);
      const double left = HorizontalDistance(target_, now);
      stages_->Observe(start > goal ? (start - left) / (start - goal) : 1.0, left <= goal);
    }
    if (stages_->current() != before)
      stage_start_ = now;
    return "";
  }

  std::string Stage() const override { return stages_ ? stages_->Describe() : ""; }

  std::array<double, 2> Sense(const CreatureLayout& layout, const CreatureWorld& world,
                              int joint) const override {
    return BearingSense(layout, world, joint, target_);
  }

  TaskScore Score(const CreatureLayout& layout, const CreatureWorld& world) const override {
    const Eigen::Vector3d end = CentreOfMass(layout, world);
    const double s = config_.module_size_m;
    TaskScore score{TargetFitness(start_, target_, end, s), DisplacementMetrics(start_, end, s)};
    score.metrics.push_back({"final_distance_modules", HorizontalDistance(target_, end) / s});
    score.metrics.push_back({"bearing_deg", config_.task.Get<TargetSpec>().BearingDeg(trial_)});
    if (stages_) {
      const double open = TargetFitness(stage_start_, target_, end, s);
      score.fitness = stages_->Fitness(open);
      for (Metric& m : stages_->Metrics(open))
        score.metrics.push_back(std::move(m));
    }
    return score;
  }

  std::optional<Eigen::Vector3d> Marker() const override {
    if (!begun_)
      return std::nullopt;
    return Eigen::Vector3d(target_.x(), target_.y(), 0.0);
  }

 private:
  const SimConfig config_;
  const int trial_;
  std::optional<StageTrack> stages_;  // when the settings list stages
  bool begun_ = false;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d stage_start_ = Eigen::Vector3d::Zero();  // the centre of mass as the stage began
};

const bool kRegistered = RegisterTask(
    TargetSpec::kKind, [](const SimConfig& config, int trial) -> std::unique_ptr<Task> {
      return std::make_unique<TargetTask>(config, trial);
    });

}  // namespace

namespace {

// The joint's module's forward axis on the ground: its "-" half's y axis;
// its x axis if y stands up. Not normalised.
Eigen::Vector3d ModuleForward(const Eigen::Isometry3d& pose) {
  Eigen::Vector3d forward = pose.linear().col(1);
  forward.z() = 0;
  if (forward.squaredNorm() < 1e-6) {
    forward = pose.linear().col(0);
    forward.z() = 0;
  }
  return forward;
}

}  // namespace

std::array<double, 2> BearingSense(const CreatureLayout& layout, const CreatureWorld& world,
                                   int joint, const Eigen::Vector3d& target) {
  const Joint& j = layout.joints[static_cast<size_t>(joint)];
  const Eigen::Isometry3d pose = world.Group(j.minus_group).pose;
  const Eigen::Vector3d centre = pose * j.anchor;
  const Eigen::Vector3d forward = ModuleForward(pose);
  Eigen::Vector3d to_target = target - centre;
  to_target.z() = 0;
  const double norms = std::sqrt(forward.squaredNorm() * to_target.squaredNorm());
  if (norms < 1e-12)
    return {0.0, 0.0};
  // cos and sin of the angle from forward to the target, turning from
  // +x towards +y.
  return {forward.dot(to_target) / norms,
          (forward.x() * to_target.y() - forward.y() * to_target.x()) / norms};
}

std::array<double, 2> ArrivalSense(const CreatureLayout& layout, const CreatureWorld& world,
                                   int joint, const Eigen::Vector3d& from,
                                   const Eigen::Vector3d& to, double fade_m) {
  const Joint& j = layout.joints[static_cast<size_t>(joint)];
  const Eigen::Vector3d forward = ModuleForward(world.Group(j.minus_group).pose);
  Eigen::Vector3d way = to - from;
  way.z() = 0;
  // Dividing by fade_m within it: the length falls to 0 at the target.
  const double norms = std::sqrt(forward.squaredNorm()) * std::max(way.norm(), fade_m);
  if (norms < 1e-12)
    return {0.0, 0.0};
  return {forward.dot(way) / norms, (forward.x() * way.y() - forward.y() * way.x()) / norms};
}

Eigen::Vector3d TargetPoint(const Eigen::Vector3d& start, const TargetSpec& spec, int trial,
                            double module_size_m) {
  const double bearing = spec.BearingDeg(trial) * std::numbers::pi / 180.0;
  const double d = spec.distance_modules * module_size_m;
  return start + Eigen::Vector3d(d * portable::Sin(bearing), d * portable::Cos(bearing), 0.0);
}

double TargetFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& target,
                     const Eigen::Vector3d& end, double module_size_m) {
  return (HorizontalDistance(target, start) - HorizontalDistance(target, end)) / module_size_m;
}

}  // namespace molecube::sim
