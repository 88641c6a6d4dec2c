#include "worker/sim/weld_parts.h"

#include <algorithm>
#include <numeric>

namespace molecube::sim {

int PartOfFace(const CreatureLayout& layout, const FaceRef& face) {
  if (face.block >= 0)
    return static_cast<int>(layout.creatures.size()) + face.block;
  return CreatureOfModule(layout, face.module);
}

std::vector<std::pair<int, int>> WeldedPartPairs(const CreatureLayout& layout,
                                                 const std::vector<WeldState>& welds) {
  std::vector<std::pair<int, int>> pairs;
  for (const WeldState& weld : welds) {
    const int a = PartOfFace(layout, weld.latching);
    const int b = PartOfFace(layout, weld.other);
    if (a != b)
      pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

std::vector<int> WeldedGroups(int parts, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> group(static_cast<size_t>(parts));
  std::iota(group.begin(), group.end(), 0);
  // Few parts: relabel until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [a, b] : pairs) {
      int& ga = group[static_cast<size_t>(a)];
      int& gb = group[static_cast<size_t>(b)];
      if (ga != gb) {
        ga = gb = std::min(ga, gb);
        changed = true;
      }
    }
  }
  return group;
}

}  // namespace molecube::sim
