// The genetic operators by name: the index of their rates, statistics and
// the recorded origin of every child. One list, in the schema's order
// (molecube.v1.OperatorRates).
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace molecube {

enum class OperatorKind : int {
  kBranchSwap = 0,    // crossover
  kAddBranch,         // crossover
  kChangeMove,        // mutation
  kSmoothChangeMove,  // mutation
  kAddLeaf,           // mutation
  kRemoveLeaf,        // mutation
  kRemoveBranch,      // mutation
  kMoveBranch,        // mutation
  kSwapBranches,      // mutation
};
inline constexpr int kOperatorCount = 9;

// Crossover operators take a second parent.
bool IsCrossover(OperatorKind op);

// "branch_swap", "add_branch", ...: the schema's field names.
std::string_view OperatorName(OperatorKind op);
std::optional<OperatorKind> OperatorFromName(std::string_view name);

inline OperatorKind OperatorAt(int index) {
  return static_cast<OperatorKind>(index);
}

}  // namespace molecube
