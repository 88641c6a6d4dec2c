// The creature's geometry for drawing: every part (molecube half or passive
// cube) as triangles in assembly-time world coordinates, with the colour of
// its kind, so that a frame only has to apply its group's pose.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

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

std::vector<PartMesh> BuildMeshes(const sim::CreatureLayout& layout, double module_size);

}  // namespace molecube::replay
