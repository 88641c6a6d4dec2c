// Blocks to goal slots (worker/sim/slot_assignment.h): the assignment is
// the cheapest over every way to give each block its own slot, checked by
// brute force over random cost matrices, and it beats the greedy
// nearest-first matching where that one is crafted to fail.
#include "worker/sim/slot_assignment.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <numeric>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "common/rng.h"

namespace molecube::sim {
namespace {

using Matrix = std::vector<std::vector<double>>;

// The least summed cost over every injective assignment, by enumeration.
double BruteForceLeast(const Matrix& cost) {
  const size_t cols = cost.front().size();
  std::vector<bool> taken(cols, false);
  double best = std::numeric_limits<double>::infinity();
  std::function<void(size_t, double)> place = [&](size_t row, double sum) {
    if (row == cost.size()) {
      best = std::min(best, sum);
      return;
    }
    for (size_t c = 0; c < cols; ++c) {
      if (taken[c])
        continue;
      taken[c] = true;
      place(row + 1, sum + cost[row][c]);
      taken[c] = false;
    }
  };
  place(0, 0.0);
  return best;
}

// The greedy matching: the cheapest remaining (block, slot) pair first.
std::vector<int> Greedy(const Matrix& cost) {
  std::vector<int> slots(cost.size(), -1);
  std::set<size_t> free_slots;
  for (size_t c = 0; c < cost.front().size(); ++c)
    free_slots.insert(c);
  for (size_t k = 0; k < cost.size(); ++k) {
    double least = std::numeric_limits<double>::infinity();
    size_t row = 0, col = 0;
    for (size_t r = 0; r < cost.size(); ++r) {
      if (slots[r] >= 0)
        continue;
      for (size_t c : free_slots) {
        if (cost[r][c] < least) {
          least = cost[r][c];
          row = r;
          col = c;
        }
      }
    }
    slots[row] = static_cast<int>(col);
    free_slots.erase(col);
  }
  return slots;
}

TEST(SlotAssignment, IsTheCheapestOfEveryAssignment) {
  Rng rng(20261224);
  int greedy_worse = 0;
  for (int i = 0; i < 400; ++i) {
    const auto blocks = static_cast<size_t>(rng.UniformInt(1, 6));
    const auto slots = blocks + static_cast<size_t>(rng.UniformInt(0, 2));
    Matrix cost(blocks, std::vector<double>(slots));
    for (auto& row : cost) {
      for (double& c : row)  // distances, with ties now and then
        c = i % 4 == 0 ? static_cast<double>(rng.UniformInt(0, 3)) : 10 * rng.UniformReal();
    }
    const std::vector<int> assigned = OptimalSlots(cost);
    ASSERT_EQ(assigned.size(), blocks);
    std::set<int> used(assigned.begin(), assigned.end());
    EXPECT_EQ(used.size(), blocks) << "matrix " << i << ": a slot used twice";
    for (int s : assigned) {
      EXPECT_GE(s, 0);
      EXPECT_LT(s, static_cast<int>(slots));
    }
    EXPECT_NEAR(AssignmentCost(cost, assigned), BruteForceLeast(cost), 1e-9) << "matrix " << i;
    if (AssignmentCost(cost, Greedy(cost)) > AssignmentCost(cost, assigned) + 1e-9)
      ++greedy_worse;
  }
  std::printf("[figure] greedy matching costs more in %d of 400 random cases\n", greedy_worse);
  EXPECT_GT(greedy_worse, 0);
}

TEST(SlotAssignment, BeatsTheGreedyMatchingOnACraftedCase) {
  // Block 0 is nearest slot 0 (1 module), but block 1 is almost as near it
  // and far from everything else: greedy gives slot 0 to block 0 and leaves
  // block 1 a 100-module walk.
  const Matrix cost = {{1.0, 2.0}, {1.1, 100.0}};
  const std::vector<int> greedy = Greedy(cost);
  EXPECT_EQ(greedy, (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(AssignmentCost(cost, greedy), 101.0);
  const std::vector<int> optimal = OptimalSlots(cost);
  EXPECT_EQ(optimal, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(AssignmentCost(cost, optimal), 3.1);
}

TEST(SlotAssignment, NoBlocksNoSlots) {
  EXPECT_TRUE(OptimalSlots({}).empty());
}

}  // namespace
}  // namespace molecube::sim
