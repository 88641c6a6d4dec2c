#include "worker/sim/controller.h"

#include <Eigen/Geometry>

#include "common/check.h"
#include "common/kind_registry.h"
#include "worker/sim/bullet_eigen.h"
#include "worker/sim/world_settings.h"

namespace molecube::sim {

namespace {

struct Runtime {
  std::string name;
  ControllerFactory make;
};
using Registry = KindRegistry<Runtime>;

}  // namespace

Sensors::Sensors(const CreatureLayout& layout, const CreatureWorld& world,
                 const Eigen::Vector3d& gravity_direction, double time_s, const Task* task,
                 std::span<const double> tick_velocities)
    : layout_(layout),
      world_(world),
      gravity_world_(gravity_direction),
      time_s_(time_s),
      task_(task),
      tick_velocities_(tick_velocities) {}

Eigen::Vector3d GravityDirection(const SimConfig& config) {
  const Eigen::Vector3d g = ToEigen(molecube::sim::Gravity(config));
  const double norm = g.norm();
  return norm > 0 ? Eigen::Vector3d(g / norm) : Eigen::Vector3d::Zero();
}

double Sensors::JointAngle(int joint) const {
  return world_.JointAngle(first_joint_ + joint);
}

double Sensors::JointVelocity(int joint) const {
  if (!tick_velocities_.empty())
    return tick_velocities_[JointIndex(joint)];
  return world_.JointVelocity(first_joint_ + joint);
}

Eigen::Vector3d Sensors::Gravity(int joint) const {
  const Joint& j = layout_.joints[JointIndex(joint)];
  return world_.Group(j.minus_group).pose.linear().transpose() * gravity_world_;
}

std::array<double, 2> Sensors::TaskSensors(int joint) const {
  if (task_ == nullptr)
    return {0.0, 0.0};
  return task_->Sense(layout_, world_, first_joint_ + joint);
}

const Sensors::ConnectorReadings& Sensors::SenseConnectors() const {
  if (!readings_)
    readings_ = std::make_shared<ConnectorReadings>();
  if (!readings_->sensed)
    world_.SenseConnectors(&readings_->touching, &readings_->latched);
  readings_->sensed = true;
  return *readings_;
}

bool Sensors::Touching(int joint) const {
  const std::vector<uint8_t>& touching = SenseConnectors().touching;
  const auto module = static_cast<size_t>(layout_.joints[JointIndex(joint)].module);
  return module < touching.size() && touching[module] != 0;
}

bool Sensors::Latched(int joint) const {
  const std::vector<uint8_t>& latched = SenseConnectors().latched;
  const auto module = static_cast<size_t>(layout_.joints[JointIndex(joint)].module);
  return module < latched.size() && latched[module] != 0;
}

Sensors Sensors::OfCreature(const CreatureRange& creature) const {
  if (!readings_)  // made now, so that every creature's view shares it
    readings_ = std::make_shared<ConnectorReadings>();
  Sensors view = *this;
  view.first_joint_ = creature.first_joint;
  return view;
}

std::unique_ptr<Controller> MakeController(const Genome& genome, const CreatureLayout& layout,
                                           const SimConfig& config) {
  const Runtime* runtime = Registry::Find(config.controller.kind());
  MOLECUBE_CHECK(runtime != nullptr, "no runtime registered for controller {}",
                 config.controller.kind());
  return runtime->make(genome, layout, config);
}

bool RegisterControllerRuntime(std::string_view name, ControllerFactory factory) {
  return Registry::Register({std::string(name), std::move(factory)});
}

const ControllerFactory* FindControllerRuntime(std::string_view name) {
  const Runtime* runtime = Registry::Find(name);
  return runtime == nullptr ? nullptr : &runtime->make;
}

}  // namespace molecube::sim
