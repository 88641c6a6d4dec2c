#include "worker/sim/tasks/push_task.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "worker/sim/fitness.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/stage_track.h"
#include "worker/sim/tasks/locomotion_task.h"

namespace molecube::sim {

namespace {

// The horizontal distance (m) from a point to a box of this size standing
// in this state: 0 over its footprint.
double DistanceToBox(const Eigen::Vector3d& point, const GroupState& box,
                     const Eigen::Vector3d& size) {
  Eigen::Vector3d local = box.pose.linear().transpose() * (point - box.com);
  const Eigen::Vector3d half = size / 2;
  Eigen::Vector3d outside = Eigen::Vector3d::Zero();
  for (int i = 0; i < 2; ++i)
    outside[i] = std::max(0.0, std::abs(local[i]) - half[i]);
  return outside.head<2>().norm();
}

// The horizontal distance (m) from the creature's nearest part corner to
// the box's footprint: 0 once a part is over it or touches it.
double CreatureToBox(const CreatureLayout& layout, const CreatureWorld& world,
                     const GroupState& box, const Eigen::Vector3d& size, double module_size_m) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Part& part : layout.parts) {
    const Eigen::Isometry3d pose = world.Group(part.group).pose;
    const int orientation = layout.orientation_of_module[static_cast<size_t>(part.module)];
    for (const Eigen::Vector3d& v : ShrunkPartVertices(part.kind, orientation, module_size_m, 0.0))
      nearest =
          std::min(nearest, DistanceToBox(pose * (part.module_centre + part.axes * v), box, size));
  }
  return nearest;
}

class PushTask final : public Task {
 public:
  explicit PushTask(const SimConfig& config) : config_(config), spec_(config.task.Get<PushSpec>()) {
    if (!spec_.stages.empty())
      stages_.emplace(spec_.stages);
  }

  void Begin(const CreatureLayout& layout, CreatureWorld& world) override {
    start_ = CentreOfMass(layout, world);
    const BoxBody box = PlaceBox(layout, world, config_);
    box_start_ = box.pose.translation();
    box_size_ = box.size;
    box_ = world.AddBox(box);
    reach_start_ = CreatureToBox(layout, world, world.Box(box_), box_size_, config_.module_size_m);
  }

  std::string Observe(const CreatureLayout& layout, const CreatureWorld& world) override {
    if (stages_)
      ObserveStage(layout, world);
    const GroupState s = world.Box(box_);
    if (!s.com.allFinite() || !s.linear_velocity.allFinite())
      return "the box: position or velocity is not finite";
    if (s.linear_velocity.norm() > config_.max_speed_m_s) {
      return fmt::format("the box: speed {:.1f} m/s above {} m/s", s.linear_velocity.norm(),
                         config_.max_speed_m_s);
    }
    if (s.com.z() < -config_.sink_limit_modules * config_.module_size_m)
      return fmt::format("the box sank {:.3f} m below the ground", -s.com.z());
    return "";
  }

  TaskScore Score(const CreatureLayout& layout, const CreatureWorld& world) const override {
    const double s = config_.module_size_m;
    const Eigen::Vector3d box_end = world.Box(box_).com;
    const double pushed = PushFitness(box_start_, box_end, config_);
    TaskScore score{pushed, DisplacementMetrics(start_, CentreOfMass(layout, world), s)};
    for (Metric& m : DisplacementMetrics(box_start_, box_end, s, "box_"))
      score.metrics.push_back(std::move(m));
    if (stages_) {
      // The open stage's measure at the end of the motion, as the task's
      // own fitness is taken.
      const double open = stages_->stage().kind == kPushBox ? pushed : ReachMeasure(layout, world);
      score.fitness = stages_->Fitness(open);
      for (Metric& m : stages_->Metrics(open))
        score.metrics.push_back(std::move(m));
    }
    return score;
  }

  std::optional<Eigen::Vector3d> Marker() const override {
    if (box_ < 0)
      return std::nullopt;
    return box_start_;
  }

 private:
  // REACH_BOX: the distance from the creature's nearest part to the box's
  // footprint closed (module units); PUSH_BOX: the box pushed, the fitness
  // above.
  // Closed, each ends at its goal_modules, its share the way there.
  void ObserveStage(const CreatureLayout& layout, const CreatureWorld& world) {
    const StageSpec& stage = stages_->stage();
    const double s = config_.module_size_m;
    if (stage.kind == kPushBox) {
      const double pushed = PushFitness(box_start_, world.Box(box_).com, config_);
      stages_->Observe(stages_->open() ? pushed : pushed / stage.goal_modules,
                       pushed >= stage.goal_modules);
      return;
    }
    const double distance =
        CreatureToBox(layout, world, world.Box(box_), box_size_, config_.module_size_m);
    if (stages_->open()) {
      stages_->Observe(ReachMeasure(layout, world), false);
      return;
    }
    const double way = reach_start_ - stage.goal_modules * s;
    stages_->Observe(way > 0 ? (reach_start_ - distance) / way : 1.0,
                     distance <= stage.goal_modules * s);
  }

  double ReachMeasure(const CreatureLayout& layout, const CreatureWorld& world) const {
    return (reach_start_ -
            CreatureToBox(layout, world, world.Box(box_), box_size_, config_.module_size_m)) /
           config_.module_size_m;
  }

  const SimConfig config_;
  const PushSpec spec_;
  std::optional<StageTrack> stages_;  // when the settings list stages
  int box_ = -1;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_size_ = Eigen::Vector3d::Ones();
  double reach_start_ = 0.0;  // the creature's nearest part to the box at the start (m)
};

}  // namespace

BoxBody PlaceBox(const CreatureLayout& layout, const CreatureWorld& world,
                 const SimConfig& config) {
  const double s = config.module_size_m;
  // The creature's bounding box from its parts' true corners.
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, max_y = -min_x;
  for (const Part& part : layout.parts) {
    const Eigen::Isometry3d pose = world.Group(part.group).pose;
    const int orientation = layout.orientation_of_module[static_cast<size_t>(part.module)];
    for (const Eigen::Vector3d& v : ShrunkPartVertices(part.kind, orientation, s, 0.0)) {
      const Eigen::Vector3d w = pose * (part.module_centre + part.axes * v);
      min_x = std::min(min_x, w.x());
      max_x = std::max(max_x, w.x());
      max_y = std::max(max_y, w.y());
    }
  }
  const PushSpec& p = config.task.Get<PushSpec>();
  BoxBody box;
  box.size = Eigen::Vector3d(p.box_width_modules, p.box_depth_modules, p.box_height_modules) * s;
  box.mass_kg = p.box_mass_kg;
  box.friction = p.box_friction;
  box.pose.translation() = Eigen::Vector3d(
      (min_x + max_x) / 2, max_y + p.gap_modules * s + box.size.y() / 2, box.size.z() / 2);
  return box;
}

double PushFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                   const SimConfig& config) {
  return LocomotionFitness(start, end, config);
}

namespace {

const bool kRegistered =
    RegisterTask(PushSpec::kKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<PushTask>(config);
    });

}  // namespace

}  // namespace molecube::sim
