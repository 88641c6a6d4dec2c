#include "worker/sim/tasks/terrain_task.h"

#include <algorithm>
#include <limits>

#include "worker/sim/fitness.h"
#include "worker/sim/tasks/locomotion_task.h"
#include "worker/sim/terrain.h"
#include "worker/sim/terrain_cache.h"

namespace molecube::sim {

namespace {

class TerrainTask final : public Task {
 public:
  explicit TerrainTask(const SimConfig& config) : config_(config) {}

  double StartLift() const override {
    const TerrainSpec& t = config_.task.Get<TerrainSpec>();
    return t.kind == TerrainKind::kRough ? t.roughness_modules * config_.module_size_m : 0.0;
  }

  std::shared_ptr<const GroundSurface> Ground(const CreatureLayout& layout) override {
    return MakeTerrain(config_.task.Get<TerrainSpec>(), layout, config_.module_size_m);
  }

  void Begin(const CreatureLayout& layout, CreatureWorld& world) override {
    start_ = CentreOfMass(layout, world);
  }

  TaskScore Score(const CreatureLayout& layout, const CreatureWorld& world) const override {
    const Eigen::Vector3d end = CentreOfMass(layout, world);
    const double s = config_.module_size_m;
    TaskScore score{TerrainFitness(start_, end, config_), DisplacementMetrics(start_, end, s)};
    score.metrics.push_back({"dz_modules", (end.z() - start_.z()) / s});
    return score;
  }

 private:
  const SimConfig config_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
};

}  // namespace

std::shared_ptr<const GroundSurface> MakeTerrain(const TerrainSpec& spec,
                                                 const CreatureLayout& layout,
                                                 double module_size_m) {
  if (spec.kind == TerrainKind::kRough)
    return SharedRoughTerrain(spec, module_size_m);  // built once per process and settings
  double front = -std::numeric_limits<double>::infinity();
  for (const Part& part : layout.parts)
    front = std::max(front, part.module_centre.y() + module_size_m / 2);
  return std::make_shared<Staircase>(spec, module_size_m,
                                     front + spec.step_gap_modules * module_size_m);
}

double TerrainFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                      const SimConfig& config) {
  double fitness = LocomotionFitness(start, end, config);
  if (config.task.Get<TerrainSpec>().kind == TerrainKind::kSteps)
    fitness += (end.z() - start.z()) / config.module_size_m;
  return fitness;
}

namespace {

const bool kRegistered =
    RegisterTask(TerrainSpec::kKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<TerrainTask>(config);
    });

}  // namespace

}  // namespace molecube::sim
