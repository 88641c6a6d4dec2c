#include "common/lattice.h"

#include <cassert>

namespace molecube {

IntVec3 FaceDirection(int face) {
  static constexpr IntVec3 kDirections[kFaceCount] = {{0, 1, 0},  {0, -1, 0}, {0, 0, 1},
                                                      {0, 0, -1}, {-1, 0, 0}, {1, 0, 0}};
  assert(face >= 0 && face < kFaceCount);
  return kDirections[face];
}

int OppositeFace(int face) {
  assert(face >= 0 && face < kFaceCount);
  return face ^ 1;  // faces come in pairs: (0,1), (2,3), (4,5)
}

IntVec3 AxisOfOrientation(int orientation) {
  static constexpr IntVec3 kAxes[4] = {{1, 1, 1}, {-1, 1, 1}, {1, -1, 1}, {1, 1, -1}};
  assert(orientation >= 0 && orientation < 4);
  return kAxes[orientation];
}

Half HalfCarryingFace(int orientation, int face) {
  const IntVec3 d = AxisOfOrientation(orientation);
  const IntVec3 n = FaceDirection(face);
  const int s_dot_d = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];  // s * d_k, as n = s e_k
  return s_dot_d > 0 ? Half::kPlus : Half::kMinus;
}

std::vector<Cell> ComputeCells(const Genome& genome, const BodyTree& tree) {
  std::vector<Cell> cells(genome.modules.size());
  // Pre-order: a parent always comes before its children.
  for (size_t i = 1; i < genome.modules.size(); ++i) {
    const Cell& p = cells[tree.parent[i]];
    const IntVec3 dir = FaceDirection(tree.parent_face[i]);
    cells[i] = {p.x + dir[0], p.y + dir[1], p.z + dir[2]};
  }
  return cells;
}

}  // namespace molecube
