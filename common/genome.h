// The genome model: a creature's body as a tree of modules in depth-first
// (pre-order) order, each module with its motion directive. Plain values:
// copyable, comparable, no protobuf and no physics in them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "common/check.h"

namespace molecube {

enum class ModuleType : uint8_t {
  kMolecube = 0,  // two halves rotating about a body diagonal, one motor
  kPassive = 1,   // a plain rigid cube
};

// One sine term of paper eq. 1, as integer steps (see DirectiveSpec for the
// step sizes): alpha = amplitude_steps * amplitude_step, and so on.
struct SineTerm {
  int32_t amplitude_steps = 0;
  int32_t frequency_steps = 0;
  int32_t phase_steps = 0;
  friend bool operator==(const SineTerm&, const SineTerm&) = default;
};

// The most terms a directive holds (DirectiveSpec's K is in [1, 8]).
inline constexpr int kMaxSineTerms = 8;

// A directive's terms, held inside the module: a genome copies as one block,
// with no allocation per module. The master copies a generation's genomes
// several times over (the batch, the results kept, the checkpoint), and
// with a vector per module that was most of its time (docs/performance.md,
// table 6). A vector's interface, as far as the code uses one.
class SineTerms {
 public:
  SineTerms() = default;
  SineTerms(std::initializer_list<SineTerm> terms) {
    for (const SineTerm& t : terms)
      push_back(t);
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void push_back(const SineTerm& term) {
    MOLECUBE_CHECK(size_ < kMaxSineTerms, "a directive holds at most {} terms", kMaxSineTerms);
    terms_[size_++] = term;
  }
  void pop_back() {
    MOLECUBE_CHECK(size_ > 0, "pop_back of no term");
    --size_;
  }
  void resize(size_t size) {
    MOLECUBE_CHECK(size <= kMaxSineTerms, "{} terms; at most {}", size, kMaxSineTerms);
    for (size_t i = size_; i < size; ++i)
      terms_[i] = SineTerm{};
    size_ = static_cast<uint8_t>(size);
  }
  SineTerm& operator[](size_t i) { return terms_[i]; }
  const SineTerm& operator[](size_t i) const { return terms_[i]; }
  SineTerm* begin() { return terms_.data(); }
  SineTerm* end() { return terms_.data() + size_; }
  const SineTerm* begin() const { return terms_.data(); }
  const SineTerm* end() const { return terms_.data() + size_; }
  friend bool operator==(const SineTerms& a, const SineTerms& b) {
    if (a.size_ != b.size_)
      return false;
    for (int i = 0; i < a.size_; ++i) {
      if (!(a.terms_[i] == b.terms_[i]))
        return false;
    }
    return true;
  }

 private:
  std::array<SineTerm, kMaxSineTerms> terms_{};
  uint8_t size_ = 0;
};

// A module's motor program. Empty for a passive module.
struct Directive {
  SineTerms terms;
  friend bool operator==(const Directive&, const Directive&) = default;
};

struct Module {
  ModuleType type = ModuleType::kMolecube;
  // Molecube: 0-3, the rotation axis (lattice.h, AxisOfOrientation). Passive: 0.
  uint8_t orientation = 0;
  // Bit f set: a child is attached on face f (lattice.h, Face).
  uint8_t child_mask = 0;
  Directive directive;
  friend bool operator==(const Module&, const Module&) = default;
};

// Modules in pre-order: a module's children follow it in ascending face
// order, each followed by its own subtree. modules[0] is the root.
struct Genome {
  std::vector<Module> modules;
  friend bool operator==(const Genome&, const Genome&) = default;
};

// The tree shape of a genome whose masks describe one tree exactly
// (body_codec.h, CheckTree): parent links and subtree extents, all derived.
struct BodyTree {
  std::vector<int> parent;       // -1 for the root
  std::vector<int> parent_face;  // face of the parent this module sits on; -1 for the root
  std::vector<int> subtree_end;  // one past the last module of i's subtree
  std::vector<std::vector<int>> children;  // ascending face order
};

// Builds the BodyTree. Precondition: CheckTree(genome) is OK (asserted).
BodyTree BuildTree(const Genome& genome);

// The pre-order walk of the child masks that BuildTree makes its tree from,
// for callers that keep the links in their own form (EditableBody):
// on_child(parent, face, child) for every link in pre-order, and
// on_leave(module, end) when module's subtree ends just before `end`.
// Iterative: stack depth does not depend on the body. Same precondition.
template <typename OnChild, typename OnLeave>
void WalkTree(const Genome& genome, OnChild on_child, OnLeave on_leave) {
  const int n = static_cast<int>(genome.modules.size());
  if (n == 0)
    return;
  struct Frame {
    int module;
    int face;  // the next face to look at
  };
  std::vector<Frame> stack{{0, 0}};
  int next = 1;
  while (!stack.empty()) {
    Frame& top = stack.back();
    const uint8_t mask = genome.modules[top.module].child_mask;
    while (top.face < 6 && !(mask & (1u << top.face)))
      ++top.face;
    if (top.face == 6) {
      on_leave(top.module, next);
      stack.pop_back();
      continue;
    }
    const int child = next++;
    MOLECUBE_CHECK(child < n, "the child masks need more modules than the genome's {}", n);
    on_child(top.module, top.face, child);
    ++top.face;
    stack.push_back({child, 0});
  }
}

}  // namespace molecube
