#include "worker/sim/slot_assignment.h"

#include <cmath>
#include <limits>

#include "common/check.h"

namespace molecube::sim {

// The shortest-augmenting-path form of the Hungarian method: rows (blocks)
// join one at a time; potentials u (rows) and v (columns) keep every
// reduced cost cost - u - v non-negative and zero along the matching, so
// each augmenting path found by a Dijkstra-like scan is a cheapest one.
// Index 0 of the columns is a virtual start column.
std::vector<int> OptimalSlots(const std::vector<std::vector<double>>& cost) {
  const size_t rows = cost.size();
  if (rows == 0)
    return {};
  const size_t cols = cost.front().size();
  MOLECUBE_CHECK(cols >= rows, "{} blocks for {} slots", rows, cols);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0.0), v(cols + 1, 0.0);
  std::vector<size_t> row_of(cols + 1, 0);  // the row matched to each column (0: none)
  std::vector<size_t> way(cols + 1, 0);
  for (size_t r = 1; r <= rows; ++r) {
    MOLECUBE_CHECK(cost[r - 1].size() == cols, "row {} has {} costs, not {}", r - 1,
                   cost[r - 1].size(), cols);
    // An infinite or NaN cost would leave no column to move to.
    for (const double c : cost[r - 1])
      MOLECUBE_CHECK(std::isfinite(c), "row {} has a cost of {}", r - 1, c);
    row_of[0] = r;
    size_t col = 0;
    std::vector<double> least(cols + 1, inf);
    std::vector<bool> used(cols + 1, false);
    do {
      used[col] = true;
      const size_t row = row_of[col];
      double delta = inf;
      size_t next = 0;
      for (size_t c = 1; c <= cols; ++c) {
        if (used[c])
          continue;
        const double reduced = cost[row - 1][c - 1] - u[row] - v[c];
        if (reduced < least[c]) {
          least[c] = reduced;
          way[c] = col;
        }
        if (least[c] < delta) {
          delta = least[c];
          next = c;
        }
      }
      for (size_t c = 0; c <= cols; ++c) {
        if (used[c]) {
          u[row_of[c]] += delta;
          v[c] -= delta;
        } else {
          least[c] -= delta;
        }
      }
      col = next;
    } while (row_of[col] != 0);
    // Flip the augmenting path back to the start column.
    do {
      const size_t previous = way[col];
      row_of[col] = row_of[previous];
      col = previous;
    } while (col != 0);
  }
  std::vector<int> slots(rows, -1);
  for (size_t c = 1; c <= cols; ++c) {
    if (row_of[c] != 0)
      slots[row_of[c] - 1] = static_cast<int>(c - 1);
  }
  return slots;
}

double AssignmentCost(const std::vector<std::vector<double>>& cost, const std::vector<int>& slots) {
  double sum = 0.0;
  for (size_t b = 0; b < slots.size(); ++b)
    sum += cost[b][static_cast<size_t>(slots[b])];
  return sum;
}

}  // namespace molecube::sim
