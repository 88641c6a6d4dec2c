#include "common/descriptors.h"

#include <algorithm>
#include <array>
#include <set>

#include "common/lattice.h"

namespace molecube {

namespace {

constexpr std::array<std::string_view, kDescriptorCount> kNames = {
    "module_count", "limb_count", "longest_limb", "branching", "proportion", "symmetry"};

}  // namespace

int ModuleCount(const Genome& genome) {
  return static_cast<int>(genome.modules.size());
}

int LimbCount(const Genome& genome) {
  if (genome.modules.empty())
    return 0;
  return static_cast<int>(BuildTree(genome).children[0].size());
}

int LeafCount(const Genome& genome) {
  int leaves = 0;
  for (const Module& m : genome.modules)
    leaves += m.child_mask == 0;
  return leaves;
}

int LongestLimb(const Genome& genome) {
  if (genome.modules.empty())
    return 0;
  const BodyTree tree = BuildTree(genome);
  // Pre-order: a parent comes before its children.
  std::vector<int> depth(genome.modules.size(), 0);
  int longest = 0;
  for (size_t i = 1; i < genome.modules.size(); ++i) {
    depth[i] = depth[static_cast<size_t>(tree.parent[i])] + 1;
    longest = std::max(longest, depth[i]);
  }
  return longest;
}

double Branching(const Genome& genome) {
  const int m = ModuleCount(genome);
  const int most = (m - 1) / 2;
  if (most < 1)
    return 0;
  const BodyTree tree = BuildTree(genome);
  int branching = 0;
  for (const std::vector<int>& children : tree.children)
    branching += children.size() >= 2;
  return static_cast<double>(branching) / most;
}

double Proportion(const Genome& genome) {
  if (genome.modules.empty())
    return 0;
  const std::vector<Cell> cells = ComputeCells(genome, BuildTree(genome));
  std::array<int, 3> low{0, 0, 0}, high{0, 0, 0};
  for (const Cell& c : cells) {
    const std::array<int, 3> p{c.x, c.y, c.z};
    for (int k = 0; k < 3; ++k) {
      low[k] = std::min(low[k], p[k]);
      high[k] = std::max(high[k], p[k]);
    }
  }
  std::array<int, 3> side;
  for (int k = 0; k < 3; ++k)
    side[k] = high[k] - low[k] + 1;
  return static_cast<double>(*std::min_element(side.begin(), side.end())) /
         *std::max_element(side.begin(), side.end());
}

double Symmetry(const Genome& genome) {
  if (genome.modules.empty())
    return 0;
  const std::vector<Cell> cells = ComputeCells(genome, BuildTree(genome));
  const std::set<Cell> occupied(cells.begin(), cells.end());
  double best = 0;
  for (int axis = 0; axis < 2; ++axis) {
    int off_plane = 0, mirrored = 0;
    for (const Cell& c : cells) {
      Cell mirror = c;
      int* coordinate = axis == 0 ? &mirror.x : &mirror.y;
      if (*coordinate == 0)
        continue;
      ++off_plane;
      *coordinate = -*coordinate;
      mirrored += occupied.contains(mirror);
    }
    best = std::max(best, off_plane == 0 ? 1.0 : static_cast<double>(mirrored) / off_plane);
  }
  return best;
}

std::string_view DescriptorName(Descriptor d) {
  return kNames[static_cast<size_t>(d)];
}

std::optional<Descriptor> DescriptorByName(std::string_view name) {
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name)
      return static_cast<Descriptor>(i);
  }
  return std::nullopt;
}

double DescriptorValue(Descriptor d, const Genome& genome) {
  switch (d) {
    case Descriptor::kModuleCount:
      return ModuleCount(genome);
    case Descriptor::kLimbCount:
      return LimbCount(genome);
    case Descriptor::kLongestLimb:
      return LongestLimb(genome);
    case Descriptor::kBranching:
      return Branching(genome);
    case Descriptor::kProportion:
      return Proportion(genome);
    case Descriptor::kSymmetry:
      return Symmetry(genome);
  }
  return 0;
}

}  // namespace molecube
