// The portable trigonometry: close to the C library's over many random
// arguments (a fixed seed), exact at the points that must be, and pinned to
// golden bits, so a compiler or flag that contracts its arithmetic into
// FMAs, or a changed kernel, is caught here before it moves trajectories.
#include "common/portable_math.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/rng.h"

namespace molecube::portable {
namespace {

// The distance in ulp of the larger magnitude, with an absolute floor near
// zero (a sine's zero crossing has no relative accuracy to speak of).
double UlpError(double got, double want) {
  const double scale = std::max({std::abs(want), std::abs(got), 1e-3});
  return std::abs(got - want) / (scale * 0x1p-52);
}

TEST(PortableMath, CloseToTheCLibraryOnRandomArguments) {
  Rng rng(2026);
  double worst_sin = 0, worst_cos = 0, worst_tan = 0, worst_atan = 0, worst_atan2 = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = (rng.UniformReal() * 2 - 1) * (i % 2 ? 50 : 2000);
    worst_sin = std::max(worst_sin, UlpError(Sin(x), std::sin(x)));
    worst_cos = std::max(worst_cos, UlpError(Cos(x), std::cos(x)));
    if (std::abs(std::cos(x)) > 1e-3)
      worst_tan = std::max(worst_tan, UlpError(Tan(x), std::tan(x)));
    const double a = (rng.UniformReal() * 2 - 1) * (i % 3 ? 3 : 1e6);
    worst_atan = std::max(worst_atan, UlpError(Atan(a), std::atan(a)));
    const double y = rng.UniformReal() * 2 - 1;
    worst_atan2 = std::max(worst_atan2, UlpError(Atan2(y, a), std::atan2(y, a)));
  }
  EXPECT_LT(worst_sin, 4);
  EXPECT_LT(worst_cos, 4);
  EXPECT_LT(worst_tan, 8);
  EXPECT_LT(worst_atan, 4);
  EXPECT_LT(worst_atan2, 4);
}

TEST(PortableMath, ExactWhereItMustBe) {
  EXPECT_EQ(Sin(0.0), 0.0);
  EXPECT_EQ(Cos(0.0), 1.0);
  EXPECT_EQ(Atan(0.0), 0.0);
  EXPECT_EQ(Atan2(0.0, 1.0), 0.0);
  EXPECT_EQ(Atan2(1.0, 0.0), std::numbers::pi / 2);
  EXPECT_EQ(Atan2(0.0, -1.0), std::numbers::pi);
  EXPECT_EQ(Atan2(-0.0, -1.0), -std::numbers::pi);
  EXPECT_EQ(Sin(-1.25), -Sin(1.25));
  EXPECT_EQ(Cos(-1.25), Cos(1.25));
  EXPECT_TRUE(std::isnan(Sin(INFINITY)));
  EXPECT_EQ(Atan(INFINITY), std::numbers::pi / 2);
}

TEST(PortableMath, GoldenBits) {
  // What this implementation gives on every machine. If these change, every
  // fitness may change: see tests/integration/test_golden.py.
  EXPECT_EQ(Sin(0.5), 0x1.eaee8744b05fp-2);
  EXPECT_EQ(Cos(2.0), -0x1.aa22657537205p-2);
  EXPECT_EQ(Sin(100.0), -0x1.03425b78c4db8p-1);
  EXPECT_EQ(Atan(0.3), 0x1.2a73a661eaf06p-2);
  EXPECT_EQ(Atan2(-0.2, -0.7), -0x1.6e8062854db5ep+1);
  EXPECT_EQ(Sin(37.1), -0x1.20b8b5af8b978p-1);
}

}  // namespace
}  // namespace molecube::portable
