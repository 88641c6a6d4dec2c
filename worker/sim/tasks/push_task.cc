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
    // The first stage begins where the box was placed: a one-stage
    // PUSH_BOX is PUSH's own fitness to the bit.
    stage_box_ = box_start_;
    stage_reach_ = CreatureToBox(layout, world, world.Box(box_), box_size_, config_.module_size_m);
  }

  std::string Observe(const CreatureLayout& layout, const CreatureWorld& world) override {
    if (stages_)
      ObserveStage(layout, world);
    return BoxError(world.Box(box_), config_, "the box");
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
      const double open = StageMeasure(layout, world);
      score.fitness = stages_->Fitness(open);
      for (Metric& m : stages_->Metrics(open))
        score.metrics.push_back(std::move(m));
    }
    return score;
  }

  std::string Stage() const override { return stages_ ? stages_->Describe() : ""; }

  std::optional<Eigen::Vector3d> Marker() const override {
    if (box_ < 0)
      return std::nullopt;
    return box_start_;
  }

 private:
  // REACH_BOX: the distance from the creature's nearest part corner to the
  // box closed (module units); PUSH_BOX: the box pushed (paper eq. 2). Each
  // from where things stood when the stage began, so that a stage starts
  // at 0 and the fitness is continuous where it begins. Closed, each ends
  // at its goal_modules, its share the way there.
  void ObserveStage(const CreatureLayout& layout, const CreatureWorld& world) {
    const StageSpec& stage = stages_->stage();
    const double measure = StageMeasure(layout, world);
    const int before = stages_->current();
    if (stages_->open()) {
      stages_->Observe(measure, false);
    } else if (stage.kind == kPushBox) {
      stages_->Observe(measure / stage.goal_modules, measure >= stage.goal_modules);
    } else {
      const double way = stage_reach_ / config_.module_size_m - stage.goal_modules;
      stages_->Observe(way > 0 ? measure / way : 1.0, measure >= way);
    }
    if (stages_->current() != before)
      MarkStageStart(layout, world);
  }

  // The current stage's measure (module units) since it began.
  double StageMeasure(const CreatureLayout& layout, const CreatureWorld& world) const {
    if (stages_->stage().kind == kPushBox)
      return PushFitness(stage_box_, world.Box(box_).com, config_);
    return (stage_reach_ -
            CreatureToBox(layout, world, world.Box(box_), box_size_, config_.module_size_m)) /
           config_.module_size_m;
  }

  void MarkStageStart(const CreatureLayout& layout, const CreatureWorld& world) {
    stage_box_ = world.Box(box_).com;
    stage_reach_ = CreatureToBox(layout, world, world.Box(box_), box_size_, config_.module_size_m);
  }

  const SimConfig config_;
  const PushSpec spec_;
  std::optional<StageTrack> stages_;  // when the settings list stages
  int box_ = -1;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_size_ = Eigen::Vector3d::Ones();
  // Where the current stage began: the box's centre, and the creature's
  // nearest part's distance to the box (m).
  Eigen::Vector3d stage_box_ = Eigen::Vector3d::Zero();
  double stage_reach_ = 0.0;
};

}  // namespace

BoxBody PlaceBox(const CreatureLayout& layout, const CreatureWorld& world,
                 const SimConfig& config) {
  const double s = config.module_size_m;
  const Eigen::Vector3d front = CreatureFront(layout, world, s);
  const PushSpec& p = config.task.Get<PushSpec>();
  BoxBody box;
  box.size = Eigen::Vector3d(p.box_width_modules, p.box_depth_modules, p.box_height_modules) * s;
  box.mass_kg = p.box_mass_kg;
  box.friction = p.box_friction;
  box.pose.translation() = Eigen::Vector3d(
      front.x(), front.y() + p.gap_modules * s + box.size.y() / 2, box.size.z() / 2);
  return box;
}

Eigen::Vector3d CreatureFront(const CreatureLayout& layout, const CreatureWorld& world,
                              double module_size_m) {
  // The creature's bounding box from its parts' true corners.
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, max_y = -min_x;
  for (const Part& part : layout.parts) {
    const Eigen::Isometry3d pose = world.Group(part.group).pose;
    const int orientation = layout.orientation_of_module[static_cast<size_t>(part.module)];
    for (const Eigen::Vector3d& v :
         ShrunkPartVertices(part.kind, orientation, module_size_m, 0.0)) {
      const Eigen::Vector3d w = pose * (part.module_centre + part.axes * v);
      min_x = std::min(min_x, w.x());
      max_x = std::max(max_x, w.x());
      max_y = std::max(max_y, w.y());
    }
  }
  return {(min_x + max_x) / 2, max_y, 0.0};
}

// The distance (m) from a point to a box of this size in this state: 0 on
// or inside it, however the box has turned.
double DistanceToBox(const Eigen::Vector3d& point, const GroupState& box,
                     const Eigen::Vector3d& size) {
  const Eigen::Vector3d local = box.pose.linear().transpose() * (point - box.com);
  const Eigen::Vector3d half = size / 2;
  Eigen::Vector3d outside = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i)
    outside[i] = std::max(0.0, std::abs(local[i]) - half[i]);
  return outside.norm();
}

// The distance (m) from the nearest corner of the creature's parts to the
// box: 0 once a corner touches it. A part's edge or face can touch the
// box a little before its corners come within the distance.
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

std::string BoxError(const GroupState& box, const SimConfig& config, std::string_view what) {
  if (!box.com.allFinite() || !box.linear_velocity.allFinite())
    return fmt::format("{}: position or velocity is not finite", what);
  if (box.linear_velocity.norm() > config.max_speed_m_s) {
    return fmt::format("{}: speed {:.1f} m/s above {} m/s", what, box.linear_velocity.norm(),
                       config.max_speed_m_s);
  }
  if (box.com.z() < -config.sink_limit_modules * config.module_size_m)
    return fmt::format("{} sank {:.3f} m below the ground", what, -box.com.z());
  return "";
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
