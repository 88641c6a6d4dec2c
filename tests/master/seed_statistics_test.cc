// The statistics across seeds against known values: Student's t quantiles
// in closed form where there is one (1 to 4 degrees of freedom), else
// SciPy 1.10's stats.t, whose own quantiles are good to about 1e-10 (its
// 4.302652729911275 for 2 degrees is 1.6e-10 above the closed form's
// 4.302652729749464); the Mann-Whitney U of a small
// textbook example worked by hand (ranks 3+5+7+8+9 = 32, U = 32 - 15 = 17;
// of the 126 arrangements 7 give U <= 3, so p = 14/126) and a tied one,
// larger ones against SciPy's mannwhitneyu (exact, and asymptotic with
// ties), and
// Holm's adjustment worked by hand.
#include "master/campaign/seed_statistics.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace molecube {
namespace {

TEST(SeedStatistics, StudentTQuantilesAsInTheTables) {
  // Closed forms: tan(pi (p - 1/2)); (2p - 1) / sqrt(2p(1 - p)); and for 4
  // degrees 2 sqrt(cos(acos(sqrt(a)) / 3) / sqrt(a) - 1) with a = 4p(1 - p).
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.706204736174696, 1e-11);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.302652729749464, 1e-12);
  EXPECT_NEAR(StudentTQuantile(0.975, 4), 2.7764451051977934, 1e-12);
  EXPECT_NEAR(StudentTQuantile(0.995, 4), 4.604094871349992, 1e-12);
  // SciPy's, and the tables' 2.262, 2.045, -2.015.
  EXPECT_NEAR(StudentTQuantile(0.975, 9), 2.2621571627409915, 1e-9);
  EXPECT_NEAR(StudentTQuantile(0.975, 29), 2.045229642132703, 1e-9);
  // 3 degrees: the root of the closed-form CDF 1/2 + (t / (sqrt(3) (1 + t^2 / 3)) +
  // atan(t / sqrt(3))) / pi, where SciPy says 5.84090929975643 (its CDF 2.4e-11 short).
  EXPECT_NEAR(StudentTQuantile(0.995, 3), 5.840909309733332, 1e-12);
  EXPECT_NEAR(StudentTQuantile(0.05, 5), -2.0150483726691575, 1e-9);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e6), 1.9599663568141066, 1e-8);  // the normal's
  EXPECT_NEAR(StudentTCdf(1.5, 7), 0.911350756505015, 1e-12);
  EXPECT_NEAR(StudentTCdf(-2.0, 3), 0.06966298427942155, 1e-12);
  EXPECT_TRUE(std::isnan(StudentTQuantile(1.0, 4)));
}

TEST(SeedStatistics, MeanConfidenceInterval) {
  const std::vector<double> v = {2.1, 2.5, 3.3, 3.9, 4.0};
  const Interval ci = MeanConfidenceInterval(v);
  EXPECT_NEAR(ci.low, 2.115229941575546, 1e-10);
  EXPECT_NEAR(ci.high, 4.204770058424454, 1e-10);
  EXPECT_TRUE(std::isnan(MeanConfidenceInterval(std::vector<double>{1.0}).low));
  EXPECT_DOUBLE_EQ(Median(v), 3.3);
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{4, 1, 3, 2}), 2.5);
}

TEST(SeedStatistics, MannWhitneyExactTextbookExample) {
  const std::vector<double> a = {19, 22, 16, 29, 24}, b = {20, 11, 17, 12};
  const MannWhitney r = MannWhitneyU(a, b);
  EXPECT_EQ(r.u, 17);
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR(r.p_value, 14.0 / 126, 1e-12);
  // The other way round: U' = n1 n2 - U, the same p.
  const MannWhitney swapped = MannWhitneyU(b, a);
  EXPECT_EQ(swapped.u, 3);
  EXPECT_NEAR(swapped.p_value, r.p_value, 1e-12);
  // Complete separation of 3 and 3: p = 2 / C(6, 3).
  EXPECT_NEAR(MannWhitneyU(std::vector<double>{1, 2, 3}, std::vector<double>{4, 5, 6}).p_value, 0.1,
              1e-12);
}

TEST(SeedStatistics, MannWhitneyAsSciPyHasIt) {
  const std::vector<double> x = {-0.802, -1.324, -0.248, 0.42,  1.136,
                                 0.11,   -0.553, -0.785, 0.749, 1.635};
  const std::vector<double> y = {1.073,  -0.433, -0.158, 2.4,   1.003,
                                 -0.932, 0.716,  -0.363, 0.171, 0.312};
  const MannWhitney exact = MannWhitneyU(x, y);
  EXPECT_EQ(exact.u, 41);
  EXPECT_TRUE(exact.exact);
  EXPECT_NEAR(exact.p_value, 0.5288488601182101, 1e-12);
  // Ties, small: the exact permutation p over midranks. {1, 2} against {2, 3}:
  // ranks 1, 2.5 | 2.5, 4; of the 6 ways to pick two, the rank sums are
  // 3.5, 3.5, 5, 5, 6.5, 6.5 around a mean of 5, and the observed 3.5 is
  // matched or passed by 4 of them: p = 4/6.
  const MannWhitney small = MannWhitneyU(std::vector<double>{1, 2}, std::vector<double>{2, 3});
  EXPECT_EQ(small.u, 0.5);
  EXPECT_TRUE(small.exact);
  EXPECT_NEAR(small.p_value, 4.0 / 6, 1e-12);
  // Ties, large (21 x 21 > 400 pairs): the normal approximation with tie and
  // continuity corrections, as SciPy's asymptotic method.
  std::vector<double> c, d;
  for (int i = 0; i < 21; ++i) {
    c.push_back(i % 7);
    d.push_back(i * 3 % 7 + 1);
  }
  const MannWhitney tied = MannWhitneyU(c, d);
  EXPECT_EQ(tied.u, 162);
  EXPECT_FALSE(tied.exact);
  EXPECT_NEAR(tied.p_value, 0.14099579292854025, 1e-12);
  // All equal: no evidence.
  EXPECT_EQ(MannWhitneyU(std::vector<double>{2, 2}, std::vector<double>{2, 2, 2}).p_value, 1.0);
}

TEST(SeedStatistics, VarghaDelaneyA12) {
  const std::vector<double> low = {1, 2, 3}, high = {4, 5, 6};
  EXPECT_EQ(VarghaDelaneyA12(high, low), 1.0);
  EXPECT_EQ(VarghaDelaneyA12(low, high), 0.0);
  EXPECT_EQ(VarghaDelaneyA12(low, low), 0.5);
  const std::vector<double> a = {19, 22, 16, 29, 24}, b = {20, 11, 17, 12};
  EXPECT_DOUBLE_EQ(VarghaDelaneyA12(a, b), 17.0 / 20);  // U / (n1 n2)
}

TEST(SeedStatistics, HolmAdjustment) {
  const std::vector<double> p = {0.01, 0.04, 0.03};
  // Sorted: 0.01 x 3 = 0.03; 0.03 x 2 = 0.06; 0.04 x 1 = 0.04, raised to 0.06.
  const std::vector<double> adjusted = HolmAdjusted(p);
  EXPECT_NEAR(adjusted[0], 0.03, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[2], 0.06, 1e-15);
  EXPECT_EQ(HolmAdjusted(std::vector<double>{0.6, 0.9})[1], 1.0);  // capped at 1
}

}  // namespace
}  // namespace molecube
