#include "master/evolution/operator_kind.h"

#include <array>

namespace molecube {

namespace {

constexpr std::array<std::string_view, kOperatorCount> kNames = {
    "branch_swap", "add_branch",    "change_move", "smooth_change_move", "add_leaf",
    "remove_leaf", "remove_branch", "move_branch", "swap_branches",
};

}  // namespace

bool IsCrossover(OperatorKind op) {
  return op == OperatorKind::kBranchSwap || op == OperatorKind::kAddBranch;
}

std::string_view OperatorName(OperatorKind op) {
  return kNames[static_cast<size_t>(op)];
}

std::optional<OperatorKind> OperatorFromName(std::string_view name) {
  for (int i = 0; i < kOperatorCount; ++i) {
    if (kNames[static_cast<size_t>(i)] == name)
      return OperatorAt(i);
  }
  return std::nullopt;
}

}  // namespace molecube
