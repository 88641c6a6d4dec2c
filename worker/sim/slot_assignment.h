// Which goal slot each free block counts for (BUILD, docs/tasks.md): the
// assignment of blocks to slots whose summed cost (distance) is least, by
// the Hungarian method (Kuhn 1955, Munkres 1957) in O(n^3) for n blocks
// and slots. Greedy nearest-first matching can cost arbitrarily more: a
// block that takes its nearest slot may leave another block only a far
// one. Pure and deterministic.
#pragma once

#include <vector>

namespace molecube::sim {

// cost[b][s]: block b's cost for slot s, a rectangular matrix of finite
// values with at least as many slots as blocks. Returns the slot of each
// block (each slot used once at most) whose costs sum to the least.
std::vector<int> OptimalSlots(const std::vector<std::vector<double>>& cost);

// The summed cost of an assignment.
double AssignmentCost(const std::vector<std::vector<double>>& cost, const std::vector<int>& slots);

}  // namespace molecube::sim
