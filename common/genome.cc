#include "common/genome.h"

#include "common/check.h"

namespace molecube {

BodyTree BuildTree(const Genome& genome) {
  const int n = static_cast<int>(genome.modules.size());
  BodyTree tree;
  tree.parent.assign(n, -1);
  tree.parent_face.assign(n, -1);
  tree.subtree_end.assign(n, n);
  tree.children.assign(n, {});
  int visited = n == 0 ? 0 : 1;
  WalkTree(
      genome,
      [&](int parent, int face, int child) {
        tree.parent[child] = parent;
        tree.parent_face[child] = face;
        tree.children[parent].push_back(child);
        ++visited;
      },
      [&](int module, int end) {
        tree.subtree_end[module] = end;
      });
  MOLECUBE_CHECK(visited == n,
                 "BuildTree needs a genome that passed CheckTree: {} of {} modules reached",
                 visited, n);
  return tree;
}

}  // namespace molecube
