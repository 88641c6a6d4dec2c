// The servo's position loop (servo_loop.h): its arithmetic on many random
// command and angle sequences (fixed seed), and off, the command itself.
#include "worker/sim/servo_loop.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace molecube::sim {
namespace {

constexpr double kDt = 1.0 / 60;

// The reference is the integral of the commands from the start, but for
// what the bound drags off it; the target is the command plus the gain
// times the lag, clipped to the bound. The joint moves by anything but its
// command (stalls and slips), over many turns.
TEST(ServoLoop, TurnsAtTheCommandPlusTheGainTimesTheLagHeldWithinItsBound) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> command(-8, 8), slip(-20, 20), share(0, 1), gain(0.5, 50),
      bound(0.05, 3);
  int clipped_steps = 0;
  for (int trial = 0; trial < 200; ++trial) {
    MotorSpec spec;
    spec.position_gain_per_s = gain(rng);
    spec.max_lag_rad = bound(rng);
    ServoLoop servo(spec);
    double angle = std::uniform_real_distribution<double>(-3, 3)(rng);
    servo.Start({angle});
    double integral = angle;  // the test's own reference
    for (int step = 0; step < 300; ++step) {
      const double lag = servo.Lag(0, angle);
      ASSERT_NEAR(lag, std::remainder(integral - angle, 2 * M_PI), 1e-9)
          << "trial " << trial << " step " << step;
      const double c = command(rng);
      const double clipped = std::clamp(lag, -spec.max_lag_rad, spec.max_lag_rad);
      ASSERT_NEAR(servo.Target(0, c, angle, kDt), c + spec.position_gain_per_s * clipped,
                  1e-9 * (1 + std::abs(c) + spec.position_gain_per_s))
          << "trial " << trial << " step " << step;
      if (clipped != lag) {
        integral = angle + clipped;  // dragged along with the joint
        ++clipped_steps;
      }
      integral += c * kDt;
      angle += (share(rng) * c + slip(rng)) * kDt;
    }
  }
  EXPECT_GT(clipped_steps, 1000);  // the bound was met, not only the free case
}

TEST(ServoLoop, WithNoGainIsTheCommandBitForBit) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> value(-8, 8);
  ServoLoop servo(MotorSpec{.position_gain_per_s = 0});
  servo.Start({0.0, 1.0});
  for (int step = 0; step < 1000; ++step) {
    const double c = value(rng);
    EXPECT_EQ(std::bit_cast<uint64_t>(servo.Target(step % 2, c, value(rng), kDt)),
              std::bit_cast<uint64_t>(c));
  }
}

}  // namespace
}  // namespace molecube::sim
