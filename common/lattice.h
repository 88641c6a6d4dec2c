// Lattice geometry of a creature at assembly time: face directions, the cell
// of every module, molecube axes, and which half of a molecube carries each
// face. Pure functions; thread-safe.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "common/genome.h"

namespace molecube {

// Faces, numbered as the body word's child-mask bits.
enum Face : int {
  kFront = 0,  // +y
  kBack = 1,   // -y
  kUp = 2,     // +z
  kDown = 3,   // -z
  kLeft = 4,   // -x
  kRight = 5,  // +x
};
inline constexpr int kFaceCount = 6;

struct Cell {
  int x = 0, y = 0, z = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
  friend auto operator<=>(const Cell&, const Cell&) = default;
};

using IntVec3 = std::array<int, 3>;

// The unit lattice direction of a face (its outward normal).
IntVec3 FaceDirection(int face);
// The face on the other side: front <-> back, up <-> down, left <-> right.
int OppositeFace(int face);
// A molecube's rotation axis d in {-1,1}^3 for orientation 0-3:
// (1,1,1), (-1,1,1), (1,-1,1), (1,1,-1).
IntVec3 AxisOfOrientation(int orientation);

enum class Half : int { kMinus = 0, kPlus = 1 };
// The half of a molecube that carries (7/8 of) a face: the face with outward
// normal s*e_k belongs to the "+" half when s*d_k > 0 (docs/model.md).
Half HalfCarryingFace(int orientation, int face);

// The cell of each module, root at (0,0,0); a child on face f of the module
// at p sits at p + FaceDirection(f). Precondition: the tree is valid.
std::vector<Cell> ComputeCells(const Genome& genome, const BodyTree& tree);

}  // namespace molecube
