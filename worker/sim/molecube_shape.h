// Geometry and mass properties of a molecube's two halves and of a passive
// cube, in module-local coordinates: the cube [-s/2, s/2]^3 at assembly
// (axis-aligned, motor at angle 0). Pure functions; thread-safe.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/lattice.h"

namespace molecube::sim {

// The 10 vertices of a half: the 4 cube corners on its side of the plane
// through the centre perpendicular to the axis d, and the 6 edge midpoints
// where that plane cuts the cube.
std::vector<Eigen::Vector3d> HalfVertices(int orientation, Half half, double size);

// The 8 corners of the cube.
std::vector<Eigen::Vector3d> CubeVertices(double size);

struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // module-local
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   // about the centroid
};

// Exact, from the closed form (docs/simulation.md): each half of a uniform
// cube has its centroid 13/(32*sqrt(3)) * s from the centre along +-d, an
// axial moment m s^2 / 6 and a transverse one 343/3072 m s^2.
MassProperties HalfMassProperties(int orientation, Half half, double size, double mass);
MassProperties CubeMassProperties(double size, double mass);

// The unit rotation axis of an orientation.
Eigen::Vector3d UnitAxis(int orientation);

}  // namespace molecube::sim
