// The one adapter between Eigen (our geometry, double) and Bullet (the
// engine, btScalar = float in Debian's build).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>

namespace molecube::sim {

inline btVector3 ToBullet(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                   static_cast<btScalar>(v.z()));
}
inline Eigen::Vector3d ToEigen(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}

inline btMatrix3x3 ToBullet(const Eigen::Matrix3d& m) {
  return btMatrix3x3(static_cast<btScalar>(m(0, 0)), static_cast<btScalar>(m(0, 1)),
                     static_cast<btScalar>(m(0, 2)), static_cast<btScalar>(m(1, 0)),
                     static_cast<btScalar>(m(1, 1)), static_cast<btScalar>(m(1, 2)),
                     static_cast<btScalar>(m(2, 0)), static_cast<btScalar>(m(2, 1)),
                     static_cast<btScalar>(m(2, 2)));
}

inline btTransform ToBullet(const Eigen::Isometry3d& t) {
  return btTransform(ToBullet(Eigen::Matrix3d(t.linear())),
                     ToBullet(Eigen::Vector3d(t.translation())));
}

inline Eigen::Isometry3d ToEigen(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      out.linear()(r, c) = b[r][c];
  }
  out.translation() = ToEigen(t.getOrigin());
  return out;
}

}  // namespace molecube::sim
