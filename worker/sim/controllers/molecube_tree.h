// The tree of a creature's molecubes alone: each joint's nearest molecube
// ancestor and, per face, its nearest molecube descendants, looking through
// passive modules (which carry no controller). The neighbourhood that the
// NEURAL messages and the CPG couplings follow.
#pragma once

#include <array>
#include <vector>

#include "common/genome.h"
#include "worker/sim/creature_layout.h"

namespace molecube::sim {

struct MolecubeTree {
  // Per joint (layout.joints order): the joint of the nearest molecube
  // ancestor, -1 for none.
  std::vector<int> parent;
  // Per joint and face of its module: the joints of the nearest molecube
  // descendants in the branch on that face.
  std::vector<std::array<std::vector<int>, 6>> children;
};

// Precondition: the genome is valid and the layout built from it.
MolecubeTree BuildMolecubeTree(const Genome& genome, const CreatureLayout& layout);

}  // namespace molecube::sim
