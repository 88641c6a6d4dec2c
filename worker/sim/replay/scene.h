// The creature's geometry for drawing: every part (molecube half or passive
// cube) as triangles in assembly-time world coordinates, with the colour of
// its kind, so that a frame only has to apply its group's pose.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "common/evaluation.h"
#include "worker/sim/creature_layout.h"

namespace molecube::replay {

using Rgb = std::array<unsigned char, 3>;

// The colours a user (and the tests) can tell apart.
inline constexpr Rgb kMinusHalfColour{235, 130, 30};  // orange
inline constexpr Rgb kPlusHalfColour{40, 110, 225};   // blue
inline constexpr Rgb kPassiveColour{150, 150, 150};   // grey

struct Triangle {
  std::array<Eigen::Vector3d, 3> corners;
  Eigen::Vector3d normal;  // outward
};

struct PartMesh {
  int group = 0;
  Rgb colour{};
  std::vector<Triangle> triangles;
  std::vector<std::vector<Eigen::Vector3d>> faces;  // the hull's polygons, for outlines
};

inline constexpr Rgb kWeldColour{70, 200, 60};  // green: a welded face
// How far towards white the odd creatures of a scene are drawn.
inline constexpr double kPaleShare = 0.45;

// The faces of the convex hull of `points` into mesh->faces, and fanned
// into triangles (wound counter-clockwise seen from outside) into
// mesh->triangles.
void BuildHull(const std::vector<Eigen::Vector3d>& points, PartMesh* mesh);

std::vector<PartMesh> BuildMeshes(const sim::CreatureLayout& layout, double module_size);

// A connector face for drawing (docs/reconfiguration.md): a square a little
// larger than the face (a weld's two faces touch: the square's rim is what
// shows), in its body's frame, the frame its pose maps to the world (a group's: assembly-time world
// coordinates; a box's: its own).
struct FaceSquare {
  int group = -1;                          // the creature's rigid group that carries it, or -1
  int box = -1;                            // else the task's box
  std::array<Eigen::Vector3d, 4> corners;  // in order around the square
  Eigen::Vector3d normal;                  // outward
};
// box_sizes: the task's boxes' edge lengths (m). Precondition: the face is
// a free face of the layout's modules, or a face of one of the boxes.
FaceSquare ConnectorSquare(const sim::CreatureLayout& layout,
                           const std::vector<Eigen::Vector3d>& box_sizes, const WeldFace& face,
                           double module_size);

}  // namespace molecube::replay
