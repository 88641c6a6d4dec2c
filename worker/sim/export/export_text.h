// Numbers, vectors and rotations spelled as the export formats want them:
// shortest round-trip decimals, so a file gives back the simulator's bits.
#pragma once

#include <string>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace molecube::sim::export_text {

inline std::string Num(double x) {
  return fmt::format("{}", x == 0.0 ? 0.0 : x);
}
inline std::string Vec(const Eigen::Vector3d& v) {
  return fmt::format("{} {} {}", Num(v.x()), Num(v.y()), Num(v.z()));
}
// Fixed-axis roll, pitch, yaw (URDF's and SDF's rpy): R = Rz(y) Ry(p) Rx(r).
inline std::string Rpy(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d ypr = r.eulerAngles(2, 1, 0);
  return fmt::format("{} {} {}", Num(ypr[2]), Num(ypr[1]), Num(ypr[0]));
}
// MJCF's quat: w x y z.
inline std::string Quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return fmt::format("{} {} {} {}", Num(q.w()), Num(q.x()), Num(q.y()), Num(q.z()));
}
inline std::string Rgba(const std::array<double, 4>& c) {
  return fmt::format("{:.4g} {:.4g} {:.4g} {:.4g}", c[0], c[1], c[2], c[3]);
}

}  // namespace molecube::sim::export_text
