// Which parts of a scene the welds join (docs/reconfiguration.md). A part
// is a creature of the scene (CreatureLayout::creatures) or a free block; a
// weld between two modules of one creature closes a loop and joins no two
// parts. The metrics' welds_at_end and ASSEMBLE's fitness count these.
#pragma once

#include <utility>
#include <vector>

#include "worker/sim/connectors.h"
#include "worker/sim/creature_layout.h"

namespace molecube::sim {

// The part of a face: its creature's index, or creature count + its block's.
int PartOfFace(const CreatureLayout& layout, const FaceRef& face);

// The distinct pairs of parts (a < b) that at least one of the welds joins,
// sorted.
std::vector<std::pair<int, int>> WeldedPartPairs(const CreatureLayout& layout,
                                                 const std::vector<WeldState>& welds);

// Each of `parts` parts' group: the smallest part it is welded to through
// the pairs, directly or through others (itself when it is welded to none).
std::vector<int> WeldedGroups(int parts, const std::vector<std::pair<int, int>>& pairs);

}  // namespace molecube::sim
