#include "viewer/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace molecube::view {

Eigen::Vector3d OrbitCamera::Eye() const {
  const double yaw = yaw_deg * std::numbers::pi / 180.0;
  const double pitch = pitch_deg * std::numbers::pi / 180.0;
  return target + distance_m * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                               std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

void OrbitCamera::Orbit(double dyaw_deg, double dpitch_deg) {
  yaw_deg = std::fmod(yaw_deg + dyaw_deg, 360.0);
  pitch_deg = std::clamp(pitch_deg + dpitch_deg, 3.0, 89.0);
}

void OrbitCamera::Zoom(double factor) {
  distance_m = std::clamp(distance_m * factor, 0.1, 100.0);
}

}  // namespace molecube::view
