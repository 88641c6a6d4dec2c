#include "worker/sim/creature_layout.h"

#include <algorithm>
#include <numeric>

#include "common/check.h"

namespace molecube::sim {

namespace {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int x) {
    while (parent_[x] != x)
      x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void Join(int a, int b) { parent_[Find(a)] = Find(b); }

 private:
  std::vector<int> parent_;
};

PartKind KindOfHalf(Half half) {
  return half == Half::kPlus ? PartKind::kPlusHalf : PartKind::kMinusHalf;
}

// The part of `module` that a neighbour on `face` is welded to.
int PartCarryingFace(const Genome& genome, const CreatureLayout& layout, int module, int face) {
  const Module& m = genome.modules[module];
  if (m.type == ModuleType::kPassive)
    return layout.parts_of_module[module][0];
  const Half half = HalfCarryingFace(m.orientation, face);
  return layout.parts_of_module[module][half == Half::kPlus ? 1 : 0];
}

// Each module's parts (a passive cube, or a molecube's two halves) at its
// cell, lifted so that the lowest cell's bottom is `lift` above the ground.
void AddParts(const Genome& genome, const std::vector<Cell>& cells, const SimConfig& config,
              double lift, CreatureLayout* out) {
  CreatureLayout& layout = *out;
  const int n = static_cast<int>(genome.modules.size());
  const double s = config.module_size_m;
  int min_z = 0;
  for (const Cell& c : cells)
    min_z = std::min(min_z, c.z);
  layout.parts_of_module.resize(n);
  for (const Module& m : genome.modules)
    layout.orientation_of_module.push_back(m.orientation);
  for (int i = 0; i < n; ++i) {
    const Module& m = genome.modules[i];
    const Eigen::Vector3d centre(cells[i].x * s, cells[i].y * s,
                                 (cells[i].z - min_z) * s + s / 2 + lift);
    auto add_part = [&](PartKind kind, MassProperties mass) {
      mass.centroid += centre;
      layout.parts_of_module[i].push_back(static_cast<int>(layout.parts.size()));
      layout.parts.push_back({i, kind, 0, centre, mass});
    };
    if (m.type == ModuleType::kPassive) {
      add_part(PartKind::kPassiveCube, CubeMassProperties(s, config.passive_mass_kg));
    } else {
      for (Half half : {Half::kMinus, Half::kPlus}) {
        add_part(KindOfHalf(half),
                 HalfMassProperties(m.orientation, half, s, config.molecube_mass_kg / 2));
      }
    }
  }
}

// Welds each child to the half of its parent that carries the face, by the
// child's half that carries the opposite face, and numbers the rigid groups.
void GroupParts(const Genome& genome, const BodyTree& tree, CreatureLayout* out) {
  CreatureLayout& layout = *out;
  const int n = static_cast<int>(genome.modules.size());
  UnionFind welds(static_cast<int>(layout.parts.size()));
  for (int c = 1; c < n; ++c) {
    const int face = tree.parent_face[c];
    welds.Join(PartCarryingFace(genome, layout, tree.parent[c], face),
               PartCarryingFace(genome, layout, c, OppositeFace(face)));
  }
  // Number the groups by first appearance, so part 0 is in group 0.
  std::vector<int> group_of_root(layout.parts.size(), -1);
  for (Part& part : layout.parts) {
    const int root = welds.Find(static_cast<int>(&part - layout.parts.data()));
    if (group_of_root[root] < 0)
      group_of_root[root] = layout.group_count++;
    part.group = group_of_root[root];
  }
}

// One joint per molecube, between the groups of its two halves.
void AddJoints(const Genome& genome, CreatureLayout* out) {
  CreatureLayout& layout = *out;
  const int n = static_cast<int>(genome.modules.size());
  for (int i = 0; i < n; ++i) {
    if (genome.modules[i].type != ModuleType::kMolecube)
      continue;
    const Part& minus = layout.parts[layout.parts_of_module[i][0]];
    const Part& plus = layout.parts[layout.parts_of_module[i][1]];
    MOLECUBE_CHECK(minus.group != plus.group,
                   "a molecube's halves weld together only through a loop");
    layout.joints.push_back(
        {i, plus.group, minus.group, minus.module_centre, UnitAxis(genome.modules[i].orientation)});
  }
}

// The group tree, breadth-first from group 0.
void OrderGroups(CreatureLayout* out) {
  CreatureLayout& layout = *out;
  layout.group_parent.assign(layout.group_count, -1);
  layout.group_parent_joint.assign(layout.group_count, -1);
  std::vector<bool> seen(layout.group_count, false);
  layout.group_order = {0};
  seen[0] = true;
  for (size_t k = 0; k < layout.group_order.size(); ++k) {
    const int g = layout.group_order[k];
    for (int j = 0; j < static_cast<int>(layout.joints.size()); ++j) {
      const Joint& joint = layout.joints[j];
      int other = -1;
      if (joint.plus_group == g)
        other = joint.minus_group;
      if (joint.minus_group == g)
        other = joint.plus_group;
      if (other < 0 || seen[other])
        continue;
      seen[other] = true;
      layout.group_parent[other] = g;
      layout.group_parent_joint[other] = j;
      layout.group_order.push_back(other);
    }
  }
  MOLECUBE_CHECK(static_cast<int>(layout.group_order.size()) == layout.group_count,
                 "{} groups ordered of {}", layout.group_order.size(), layout.group_count);
}

// Every face of a module that has neither its parent nor a child on it.
void AddFreeFaces(const Genome& genome, const BodyTree& tree, const SimConfig& config,
                  CreatureLayout* out) {
  CreatureLayout& layout = *out;
  const int n = static_cast<int>(genome.modules.size());
  std::vector<unsigned> taken(static_cast<size_t>(n), 0);
  for (int c = 1; c < n; ++c) {
    taken[static_cast<size_t>(tree.parent[c])] |= 1U << tree.parent_face[c];
    taken[static_cast<size_t>(c)] |= 1U << OppositeFace(tree.parent_face[c]);
  }
  for (int i = 0; i < n; ++i) {
    for (int face = 0; face < kFaceCount; ++face) {
      if ((taken[static_cast<size_t>(i)] & (1U << face)) != 0)
        continue;
      const IntVec3 d = FaceDirection(face);
      const Eigen::Vector3d normal(d[0], d[1], d[2]);
      const Part& part =
          layout.parts[static_cast<size_t>(PartCarryingFace(genome, layout, i, face))];
      layout.free_faces.push_back({i, face, part.group,
                                   part.module_centre + normal * (config.module_size_m / 2), normal,
                                   genome.modules[i].type == ModuleType::kMolecube});
    }
  }
}

}  // namespace

CreatureLayout BuildLayout(const Genome& genome, const SimConfig& config, double lift) {
  const int n = static_cast<int>(genome.modules.size());
  const BodyTree tree = BuildTree(genome);
  CreatureLayout layout;
  AddParts(genome, ComputeCells(genome, tree), config, lift, &layout);
  GroupParts(genome, tree, &layout);
  AddJoints(genome, &layout);
  OrderGroups(&layout);
  AddFreeFaces(genome, tree, config, &layout);
  layout.joined.assign(n, std::vector<bool>(n, false));
  for (int i = 0; i < n; ++i) {
    layout.joined[i][i] = true;
    if (tree.parent[i] >= 0)
      layout.joined[i][tree.parent[i]] = layout.joined[tree.parent[i]][i] = true;
  }
  layout.creatures.push_back({.first_module = 0,
                              .module_count = n,
                              .first_joint = 0,
                              .joint_count = static_cast<int>(layout.joints.size()),
                              .first_group = 0,
                              .group_count = layout.group_count});
  return layout;
}

int CreatureOfModule(const CreatureLayout& layout, int module) {
  for (size_t c = 0; c < layout.creatures.size(); ++c) {
    if (layout.creatures[c].HasModule(module))
      return static_cast<int>(c);
  }
  MOLECUBE_CHECK(false, "module {} belongs to no creature of the layout", module);
  return -1;
}

}  // namespace molecube::sim
