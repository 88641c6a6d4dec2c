// Lattice geometry: cells of a body, and the docs/model.md rule for which half
// of a molecube carries each face, checked against the geometry itself.
#include "common/lattice.h"

#include <gtest/gtest.h>

namespace molecube {
namespace {

TEST(Lattice, FaceDirectionsAndOpposites) {
  const IntVec3 expected[6] = {{0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {-1, 0, 0}, {1, 0, 0}};
  for (int f = 0; f < kFaceCount; ++f) {
    EXPECT_EQ(FaceDirection(f), expected[f]);
    const IntVec3 o = FaceDirection(OppositeFace(f));
    EXPECT_EQ(o[0] + expected[f][0], 0);
    EXPECT_EQ(o[1] + expected[f][1], 0);
    EXPECT_EQ(o[2] + expected[f][2], 0);
  }
}

TEST(Lattice, CellsFollowFaces) {
  // root -> front (+y) -> up (+z), and root -> right (+x).
  Genome g;
  g.modules = {Module{ModuleType::kMolecube, 0, 0b100001, {}},
               Module{ModuleType::kMolecube, 1, 0b000100, {}},
               Module{ModuleType::kMolecube, 2, 0, {}}, Module{ModuleType::kPassive, 0, 0, {}}};
  const BodyTree tree = BuildTree(g);
  const std::vector<Cell> cells = ComputeCells(g, tree);
  EXPECT_EQ(cells[0], (Cell{0, 0, 0}));
  EXPECT_EQ(cells[1], (Cell{0, 1, 0}));
  EXPECT_EQ(cells[2], (Cell{0, 1, 1}));
  EXPECT_EQ(cells[3], (Cell{1, 0, 0}));
  EXPECT_EQ(tree.parent, (std::vector<int>{-1, 0, 1, 0}));
  EXPECT_EQ(tree.parent_face, (std::vector<int>{-1, kFront, kUp, kRight}));
  EXPECT_EQ(tree.subtree_end, (std::vector<int>{4, 3, 3, 4}));
}

// The fraction of a face (outward normal n, on the unit cube [-1/2, 1/2]^3)
// lying on the "+" side of the plane d.x = 0, by sampling a fine grid.
double PlusFractionOfFace(const IntVec3& d, int face) {
  const IntVec3 n = FaceDirection(face);
  int plus = 0, total = 0;
  const int k = 200;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      const double u = (i + 0.5) / k - 0.5, v = (j + 0.5) / k - 0.5;
      double x[3];
      int axis = n[0] != 0 ? 0 : n[1] != 0 ? 1 : 2;
      x[axis] = 0.5 * n[axis];
      x[(axis + 1) % 3] = u;
      x[(axis + 2) % 3] = v;
      plus += d[0] * x[0] + d[1] * x[1] + d[2] * x[2] > 0;
      ++total;
    }
  }
  return static_cast<double>(plus) / total;
}

TEST(Lattice, CarryingHalfHoldsSevenEighthsOfEveryFace) {
  for (int orientation = 0; orientation < 4; ++orientation) {
    const IntVec3 d = AxisOfOrientation(orientation);
    for (int face = 0; face < kFaceCount; ++face) {
      const double plus = PlusFractionOfFace(d, face);
      const Half carrier = HalfCarryingFace(orientation, face);
      const double carried = carrier == Half::kPlus ? plus : 1.0 - plus;
      EXPECT_NEAR(carried, 7.0 / 8.0, 1e-2) << "orientation " << orientation << " face " << face;
    }
  }
}

TEST(Lattice, EachHalfCarriesThreeFaces) {
  for (int orientation = 0; orientation < 4; ++orientation) {
    int plus = 0;
    for (int face = 0; face < kFaceCount; ++face)
      plus += HalfCarryingFace(orientation, face) == Half::kPlus;
    EXPECT_EQ(plus, 3);
    EXPECT_EQ(HalfCarryingFace(orientation, 0) == Half::kPlus,
              HalfCarryingFace(orientation, 1) == Half::kMinus);  // opposite faces, opposite halves
  }
}

TEST(Lattice, AxesAreThePapersDiagonals) {
  EXPECT_EQ(AxisOfOrientation(0), (IntVec3{1, 1, 1}));
  EXPECT_EQ(AxisOfOrientation(1), (IntVec3{-1, 1, 1}));
  EXPECT_EQ(AxisOfOrientation(2), (IntVec3{1, -1, 1}));
  EXPECT_EQ(AxisOfOrientation(3), (IntVec3{1, 1, -1}));
}

}  // namespace
}  // namespace molecube
