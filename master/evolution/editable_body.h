// A creature's body as a tree of nodes that can be cut and grafted: the
// structural operators detach, copy and attach branches here, then write
// the result back as a pre-order genome. Directives live in the nodes, so
// they travel with their modules. Not thread-safe; cheap to copy.
#pragma once

#include <array>
#include <vector>

#include "common/genome.h"
#include "common/lattice.h"

namespace molecube {

// A place where a branch can go: face `face` of module `module`.
struct Slot {
  int module = -1;
  int face = -1;
  friend bool operator==(const Slot&, const Slot&) = default;
};

class EditableBody {
 public:
  // Precondition: CheckTree(genome) is OK.
  explicit EditableBody(const Genome& genome);

  // The attached body (every node reachable from the root) in pre-order,
  // children in ascending face order; detached nodes are left out.
  Genome ToGenome() const;

  static constexpr int kRoot = 0;
  // The attached nodes in pre-order; [0] is the root.
  std::vector<int> AttachedNodes() const;
  // The attached nodes other than the root: every branch there is.
  std::vector<int> Branches() const;
  // Attached non-root nodes without children.
  std::vector<int> Leaves() const;

  Module& module(int node) { return nodes_[node].module; }
  const Module& module(int node) const { return nodes_[node].module; }
  int parent(int node) const { return nodes_[node].parent; }
  int parent_face(int node) const { return nodes_[node].parent_face; }
  int child(int node, int face) const { return nodes_[node].child[face]; }
  // Children plus the parent, if any.
  int Connections(int node) const;
  int BranchSize(int node) const;
  // True when `node` is `ancestor` or lies in its branch.
  bool InBranch(int node, int ancestor) const;

  // Cuts `node` (not the root) and its branch off its parent.
  void Detach(int node);
  // Hangs the detached `node` on `face` of the attached `parent`. The face
  // must be empty; the result may still be invalid (a collision): callers
  // check the genome.
  void Attach(int node, int parent, int face);
  // Copies the branch of `node` in `from` into this body, detached, and
  // returns the copy's root node.
  int CopyBranch(const EditableBody& from, int node);
  // A new detached node holding `module` (its child_mask is ignored).
  int AddNode(const Module& module);

  // Empty faces of attached modules whose neighbour cell is free, that do
  // not point back at the module's parent, on modules with fewer than
  // max_connections connections: where a new leaf can go.
  std::vector<Slot> FreeSlots(int max_connections) const;

 private:
  struct Node {
    Module module;  // child_mask is rebuilt by ToGenome
    int parent = -1;
    int parent_face = -1;
    std::array<int, kFaceCount> child{-1, -1, -1, -1, -1, -1};
  };
  void AppendPreOrder(int node, std::vector<int>* out) const;
  std::vector<Node> nodes_;
  std::string controller_;  // whose genes the modules carry; ToGenome keeps it
};

}  // namespace molecube
