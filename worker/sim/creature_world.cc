#include "worker/sim/creature_world.h"

#include <map>
#include <string>
#include <vector>

#include "common/check.h"

namespace molecube::sim {

Eigen::Vector3d CentreOfMass(const CreatureLayout& layout, const CreatureWorld& world) {
  std::vector<double> mass(layout.group_count, 0.0);
  for (const Part& part : layout.parts)
    mass[part.group] += part.mass.mass;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (int g = 0; g < layout.group_count; ++g) {
    sum += mass[g] * world.Group(g).com;
    total += mass[g];
  }
  return sum / total;
}

namespace {

std::map<std::string, WorldFactory, std::less<>>& Worlds() {
  static std::map<std::string, WorldFactory, std::less<>> worlds;
  return worlds;
}

}  // namespace

std::unique_ptr<CreatureWorld> BuildWorld(const CreatureLayout& layout, const SimConfig& config,
                                          const GroundSurface* ground) {
  const auto it = Worlds().find(config.representation.kind());
  MOLECUBE_CHECK(it != Worlds().end(), "no world is registered for representation {}",
                 config.representation.kind());
  return it->second(layout, config, ground);
}

bool RegisterWorld(const std::string& name, WorldFactory factory) {
  Worlds()[name] = factory;
  return true;
}

int CreatureWorld::AddBox(const BoxBody&) {
  MOLECUBE_CHECK(false, "this world holds no boxes (every registered representation's does)");
  return -1;
}

GroupState CreatureWorld::Box(int box) const {
  MOLECUBE_CHECK(false, "box {} of a world without boxes", box);
  return {};
}

Eigen::Vector3d CreatureWorld::BoxSize(int box) const {
  MOLECUBE_CHECK(false, "box {} of a world without boxes", box);
  return {};
}

}  // namespace molecube::sim
