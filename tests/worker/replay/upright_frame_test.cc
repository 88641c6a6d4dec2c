// The upright frame both viewers draw in: for random slopes (fixed seed),
// the simulator's own gravity turned by it points straight down, and the
// ground z = 0 becomes a plane at the slope's angle from the horizontal,
// falling towards the slope's azimuth by tan(tilt) a metre, as the trials
// define it (common/trials.cc); a trial's slope is the recording's.
#include "worker/sim/replay/upright_frame.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/genome_file.h"
#include "common/rng.h"
#include "common/trials.h"
#include "worker/sim/bullet_eigen.h"
#include "worker/sim/world_settings.h"

namespace molecube::replay {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

// The angle (deg) of the ground's upward normal from the vertical, and the
// azimuth (deg, in [0, 360)) its horizontal part points to: downhill.
struct Slope {
  double tilt_deg, azimuth_deg;
};
Slope DrawnSlope(const Eigen::Isometry3d& upright) {
  const Eigen::Vector3d n = upright.linear() * Eigen::Vector3d::UnitZ();
  const double azimuth = std::atan2(n.y(), n.x()) / kDegree;
  return {std::atan2(n.head<2>().norm(), n.z()) / kDegree, azimuth < 0 ? azimuth + 360 : azimuth};
}

// The difference of two angles (deg), in [0, 180].
double AngleApart(double a_deg, double b_deg) {
  const double d = std::fmod(std::abs(a_deg - b_deg), 360.0);
  return std::min(d, 360 - d);
}

TEST(UprightFrame, TurnsTheSimulatorsGravityDownAndTheGroundToItsSlope) {
  Rng rng(20240611);
  for (int i = 0; i < 500; ++i) {
    SimConfig config;
    config.ground_tilt_deg = 45 * rng.UniformReal();
    config.ground_tilt_azimuth_deg = 720 * rng.UniformReal() - 360;
    const Eigen::Vector3d pivot(rng.UniformReal() - 0.5, rng.UniformReal() - 0.5, 0);
    const Eigen::Isometry3d upright = UprightFromWorld(config, pivot);
    SCOPED_TRACE(testing::Message() << "tilt " << config.ground_tilt_deg << " towards "
                                    << config.ground_tilt_azimuth_deg);
    // Bullet's gravity is single precision: 1e-6 of a radian is its
    // rounding, a thousand times finer than a pixel.
    const Eigen::Vector3d down = upright.linear() * sim::ToEigen(sim::Gravity(config)).normalized();
    EXPECT_NEAR((down - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-6);
    const Slope slope = DrawnSlope(upright);
    EXPECT_NEAR(slope.tilt_deg, config.ground_tilt_deg, 1e-4);
    if (config.ground_tilt_deg > 0.01) {
      EXPECT_LT(AngleApart(slope.azimuth_deg, config.ground_tilt_azimuth_deg), 1e-2);
    }
    // A metre along the ground towards the azimuth goes down by sin(tilt),
    // that is tan(tilt) per metre across: the trials' gradient.
    const double a = config.ground_tilt_azimuth_deg * kDegree;
    const Eigen::Vector3d ahead = upright * (pivot + Eigen::Vector3d(std::cos(a), std::sin(a), 0));
    const Eigen::Vector3d at_pivot = upright * pivot;
    EXPECT_NEAR((at_pivot - pivot).norm(), 0, 1e-12);  // the pivot stays
    const Eigen::Vector3d across = ahead - at_pivot;
    EXPECT_NEAR(-across.z() / across.head<2>().norm(), std::tan(config.ground_tilt_deg * kDegree),
                1e-5);
    // A rigid turn: the creature keeps its shape and its contacts.
    EXPECT_NEAR(
        (upright.linear().transpose() * upright.linear() - Eigen::Matrix3d::Identity()).norm(), 0,
        1e-12);
  }
}

TEST(UprightFrame, FlatGroundIsDrawnAsItIs) {
  const SimConfig flat;
  EXPECT_TRUE(UprightFromWorld(flat, Eigen::Vector3d(0.3, -0.2, 0))
                  .isApprox(Eigen::Isometry3d::Identity(), 0));
}

// A trial of a robust evaluation on flat ground: its drawn slope is the
// trial's own draw (tilt and direction), the one molecube-view --trial K
// and the replay JSON both use.
TEST(UprightFrame, ARecordedTrialIsDrawnOnItsSlope) {
  SimConfig config;
  config.trials.count = 4;
  config.trials.tilt_deg = 10;
  config.rest_s = 0.1;
  config.motion_s = 0.2;
  const Genome walker =
      LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/walker.pbtxt", 30);
  for (int trial = 0; trial < config.trials.count; ++trial) {
    const TrialPerturbation p = DrawTrial(config, trial);
    const Recording recording = Record(walker, config, trial);
    ASSERT_EQ(recording.trial, trial);
    const Slope slope = DrawnSlope(UprightFromWorld(recording));
    EXPECT_NEAR(slope.tilt_deg, p.tilt_deg, 1e-4) << "trial " << trial;
    if (trial > 0) {
      EXPECT_GT(p.tilt_deg, 0.01);  // the draws this test relies on
      EXPECT_LT(AngleApart(slope.azimuth_deg, p.tilt_azimuth_deg), 1e-2) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace molecube::replay
