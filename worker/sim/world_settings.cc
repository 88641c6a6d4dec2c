#include "worker/sim/world_settings.h"

#include <cmath>
#include <numbers>

#include "common/portable_math.h"
#include "worker/sim/bullet_eigen.h"

namespace molecube::sim {

double ContactThreshold(const SimConfig& config) {
  return 0.02 * config.module_size_m;
}

Eigen::Vector3d GravityVector(const SimConfig& config) {
  const double tilt = config.ground_tilt_deg * std::numbers::pi / 180;
  const double azimuth = config.ground_tilt_azimuth_deg * std::numbers::pi / 180;
  const double g = config.gravity_m_s2;
  // The project's own trigonometry: same bits on every CPU (portable_math.h).
  return {g * portable::Sin(tilt) * portable::Cos(azimuth),
          g * portable::Sin(tilt) * portable::Sin(azimuth), -g * portable::Cos(tilt)};
}

btVector3 Gravity(const SimConfig& config) {
  const Eigen::Vector3d g = GravityVector(config);
  return btVector3(static_cast<btScalar>(g.x()), static_cast<btScalar>(g.y()),
                   static_cast<btScalar>(g.z()));
}

std::unique_ptr<btRigidBody> MakeGround(const SimConfig& config, btStaticPlaneShape* shape) {
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape);
  info.m_friction = 1;
  info.m_restitution = static_cast<btScalar>(config.restitution);
  return std::make_unique<btRigidBody>(info);
}

btDefaultCollisionConstructionInfo SmallCollisionPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 256;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 16;
  return info;
}

std::unique_ptr<btConvexHullShape> BoxHull(const BoxBody& box, double margin,
                                           std::vector<btVector3>* corners) {
  auto hull = std::make_unique<btConvexHullShape>();
  corners->clear();
  for (int i = 0; i < 8; ++i) {
    const auto at = [&](int bit, double size) {
      return static_cast<btScalar>((i & bit ? 0.5 : -0.5) * size - (i & bit ? margin : -margin));
    };
    const btVector3 corner(at(1, box.size.x()), at(2, box.size.y()), at(4, box.size.z()));
    corners->push_back(corner);
    hull->addPoint(corner, /*recalculateLocalAabb=*/i == 7);
  }
  hull->setMargin(static_cast<btScalar>(margin));
  hull->initializePolyhedralFeatures();
  return hull;
}

Eigen::Vector3d BoxInertia(const BoxBody& box) {
  const Eigen::Vector3d s2 = box.size.cwiseProduct(box.size);
  return box.mass_kg / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
}

Eigen::Isometry3d JointFrame(const Joint& joint) {
  const Eigen::Vector3d z = joint.axis.normalized();
  // Any x perpendicular to z; the hinge only uses z and the zero angle.
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear().col(0) = x;
  frame.linear().col(1) = z.cross(x);
  frame.linear().col(2) = z;
  frame.translation() = joint.anchor;
  return frame;
}

}  // namespace molecube::sim
