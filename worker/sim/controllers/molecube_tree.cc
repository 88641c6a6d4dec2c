#include "worker/sim/controllers/molecube_tree.h"

namespace molecube::sim {

MolecubeTree BuildMolecubeTree(const Genome& genome, const CreatureLayout& layout) {
  const int n = static_cast<int>(genome.modules.size());
  const BodyTree tree = BuildTree(genome);
  std::vector<int> joint_of(static_cast<size_t>(n), -1);
  for (size_t j = 0; j < layout.joints.size(); ++j)
    joint_of[static_cast<size_t>(layout.joints[j].module)] = static_cast<int>(j);

  MolecubeTree result;
  result.parent.assign(layout.joints.size(), -1);
  result.children.resize(layout.joints.size());
  // Pre-order: a module's ancestors come before it, so the nearest molecube
  // ancestor and the face of that ancestor it hangs from are known by then.
  std::vector<int> ancestor(static_cast<size_t>(n), -1);       // joint
  std::vector<int> ancestor_face(static_cast<size_t>(n), -1);  // face of that ancestor
  for (int m = 1; m < n; ++m) {
    const int p = tree.parent[static_cast<size_t>(m)];
    if (joint_of[static_cast<size_t>(p)] >= 0) {
      ancestor[static_cast<size_t>(m)] = joint_of[static_cast<size_t>(p)];
      ancestor_face[static_cast<size_t>(m)] = tree.parent_face[static_cast<size_t>(m)];
    } else {
      ancestor[static_cast<size_t>(m)] = ancestor[static_cast<size_t>(p)];
      ancestor_face[static_cast<size_t>(m)] = ancestor_face[static_cast<size_t>(p)];
    }
  }
  for (int m = 0; m < n; ++m) {
    const int j = joint_of[static_cast<size_t>(m)];
    const int a = ancestor[static_cast<size_t>(m)];
    if (j < 0 || a < 0)
      continue;
    result.parent[static_cast<size_t>(j)] = a;
    result
        .children[static_cast<size_t>(a)]
                 [static_cast<size_t>(ancestor_face[static_cast<size_t>(m)])]
        .push_back(j);
  }
  return result;
}

}  // namespace molecube::sim
