// An orbit camera around a target point: yaw and pitch in degrees,
// distance in metres, z up. The window follows the creature by moving the
// target; headless renders frame the whole path once.
#pragma once

#include <Eigen/Core>

namespace molecube::view {

struct OrbitCamera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double yaw_deg = -60.0;   // from +x towards +y
  double pitch_deg = 28.0;  // above the ground plane
  double distance_m = 1.5;

  Eigen::Vector3d Eye() const;
  void Orbit(double dyaw_deg, double dpitch_deg);  // pitch stays in [3, 89]
  void Zoom(double factor);                        // distance stays in [0.1, 100] m
};

}  // namespace molecube::view
