#include "master/evolution/editable_body.h"

#include <algorithm>
#include <cassert>

namespace molecube {

EditableBody::EditableBody(const Genome& genome) : controller_(genome.controller) {
  // The links go straight into the nodes: the operators build two bodies
  // per child, and BuildTree's vectors (one per module) were most of that.
  nodes_.resize(genome.modules.size());
  for (size_t i = 0; i < genome.modules.size(); ++i)
    nodes_[i].module = genome.modules[i];
  WalkTree(
      genome,
      [&](int parent, int face, int child) {
        nodes_[parent].child[face] = child;
        nodes_[child].parent = parent;
        nodes_[child].parent_face = face;
      },
      [](int, int) {});
}

void EditableBody::AppendPreOrder(int node, std::vector<int>* out) const {
  // Iterative: a 64-module chain would be fine recursively, but a body is
  // input and stack depth should not depend on it.
  std::vector<int> stack{node};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    out->push_back(n);
    for (int f = kFaceCount - 1; f >= 0; --f) {
      if (nodes_[n].child[f] >= 0)
        stack.push_back(nodes_[n].child[f]);
    }
  }
}

std::vector<int> EditableBody::AttachedNodes() const {
  std::vector<int> out;
  if (!nodes_.empty())
    AppendPreOrder(kRoot, &out);
  return out;
}

std::vector<int> EditableBody::Branches() const {
  std::vector<int> nodes = AttachedNodes();
  if (!nodes.empty())
    nodes.erase(nodes.begin());
  return nodes;
}

std::vector<int> EditableBody::Leaves() const {
  std::vector<int> leaves;
  for (int n : Branches()) {
    if (Connections(n) == 1)
      leaves.push_back(n);
  }
  return leaves;
}

Genome EditableBody::ToGenome() const {
  Genome genome;
  genome.controller = controller_;
  const std::vector<int> attached = AttachedNodes();
  genome.modules.reserve(attached.size());
  for (int n : attached) {
    Module m = nodes_[n].module;
    m.child_mask = 0;
    for (int f = 0; f < kFaceCount; ++f) {
      if (nodes_[n].child[f] >= 0)
        m.child_mask |= static_cast<uint8_t>(1u << f);
    }
    genome.modules.push_back(m);
  }
  return genome;
}

int EditableBody::Connections(int node) const {
  int count = nodes_[node].parent >= 0 ? 1 : 0;
  for (int c : nodes_[node].child)
    count += c >= 0 ? 1 : 0;
  return count;
}

int EditableBody::BranchSize(int node) const {
  std::vector<int> nodes;
  AppendPreOrder(node, &nodes);
  return static_cast<int>(nodes.size());
}

bool EditableBody::InBranch(int node, int ancestor) const {
  for (int n = node; n >= 0; n = nodes_[n].parent) {
    if (n == ancestor)
      return true;
  }
  return false;
}

void EditableBody::Detach(int node) {
  Node& n = nodes_[node];
  assert(n.parent >= 0 && "the root cannot be detached");
  nodes_[n.parent].child[n.parent_face] = -1;
  n.parent = -1;
  n.parent_face = -1;
}

void EditableBody::Attach(int node, int parent, int face) {
  assert(nodes_[node].parent < 0 && node != kRoot);
  assert(nodes_[parent].child[face] < 0);
  nodes_[parent].child[face] = node;
  nodes_[node].parent = parent;
  nodes_[node].parent_face = face;
}

int EditableBody::CopyBranch(const EditableBody& from, int node) {
  MOLECUBE_CHECK(from.controller_ == controller_, "a branch of a {} body grafted on a {} body",
                 from.controller_, controller_);
  std::vector<int> source;
  from.AppendPreOrder(node, &source);
  std::vector<int> copy_of(from.nodes_.size(), -1);
  for (int s : source) {
    const int c = static_cast<int>(nodes_.size());
    copy_of[static_cast<size_t>(s)] = c;
    Node n;
    n.module = from.nodes_[s].module;
    if (s != node) {
      n.parent = copy_of[static_cast<size_t>(from.nodes_[s].parent)];  // pre-order: it came first
      n.parent_face = from.nodes_[s].parent_face;
      nodes_[n.parent].child[n.parent_face] = c;
    }
    nodes_.push_back(n);
  }
  return copy_of[static_cast<size_t>(node)];
}

int EditableBody::AddNode(const Module& module) {
  nodes_.push_back(Node{.module = module});
  return static_cast<int>(nodes_.size()) - 1;
}

std::vector<Slot> EditableBody::FreeSlots(int max_connections) const {
  // Vectors, not maps: a body has at most a few dozen nodes, and the
  // operators ask this of tens of thousands of children a generation.
  const std::vector<int> attached = AttachedNodes();
  std::vector<Cell> cell_of(nodes_.size());
  std::vector<Cell> occupied;
  occupied.reserve(attached.size());
  for (int n : attached) {  // pre-order: a parent's cell is known first
    Cell c;
    if (n != kRoot) {
      const Cell& p = cell_of[static_cast<size_t>(nodes_[n].parent)];
      const IntVec3 d = FaceDirection(nodes_[n].parent_face);
      c = {p.x + d[0], p.y + d[1], p.z + d[2]};
    }
    cell_of[static_cast<size_t>(n)] = c;
    occupied.push_back(c);
  }
  std::sort(occupied.begin(), occupied.end());
  std::vector<Slot> slots;
  for (int n : attached) {
    if (Connections(n) >= max_connections)
      continue;
    for (int f = 0; f < kFaceCount; ++f) {
      if (nodes_[n].child[f] >= 0)
        continue;
      if (nodes_[n].parent >= 0 && f == OppositeFace(nodes_[n].parent_face))
        continue;
      const Cell& p = cell_of[static_cast<size_t>(n)];
      const IntVec3 d = FaceDirection(f);
      if (!std::binary_search(occupied.begin(), occupied.end(),
                              Cell{p.x + d[0], p.y + d[1], p.z + d[2]}))
        slots.push_back({n, f});
    }
  }
  return slots;
}

}  // namespace molecube
