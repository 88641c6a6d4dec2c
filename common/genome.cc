#include "common/genome.h"

#include <cassert>

namespace molecube {

BodyTree BuildTree(const Genome& genome) {
  const int n = static_cast<int>(genome.modules.size());
  BodyTree tree;
  tree.parent.assign(n, -1);
  tree.parent_face.assign(n, -1);
  tree.subtree_end.assign(n, n);
  tree.children.assign(n, {});
  if (n == 0)
    return tree;

  // Iterative pre-order walk: a frame is (module, next face to look at).
  struct Frame {
    int module;
    int face;
  };
  std::vector<Frame> stack{{0, 0}};
  int next = 1;
  while (!stack.empty()) {
    Frame& top = stack.back();
    const uint8_t mask = genome.modules[top.module].child_mask;
    while (top.face < 6 && !(mask & (1u << top.face)))
      ++top.face;
    if (top.face == 6) {
      tree.subtree_end[top.module] = next;
      stack.pop_back();
      continue;
    }
    const int child = next++;
    assert(child < n && "BuildTree needs a genome that passed CheckTree");
    tree.parent[child] = top.module;
    tree.parent_face[child] = top.face;
    tree.children[top.module].push_back(child);
    ++top.face;
    stack.push_back({child, 0});
  }
  assert(next == n && "BuildTree needs a genome that passed CheckTree");
  return tree;
}

}  // namespace molecube
