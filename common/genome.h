// The genome model: a creature's body as a tree of modules in depth-first
// (pre-order) order, each module with its motion directive. Plain values:
// copyable, comparable, no protobuf and no physics in them.
#pragma once

#include <cstdint>
#include <vector>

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

// A module's motor program. Empty for a passive module.
struct Directive {
  std::vector<SineTerm> terms;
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

}  // namespace molecube
