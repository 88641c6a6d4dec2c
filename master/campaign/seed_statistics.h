// Statistics across the seeds of a campaign (molecube-master report
// --campaign): a mean's confidence interval from Student's t (right for the
// 3-30 seeds a campaign has), the Mann-Whitney U test with its two-sided
// p-value, the Vargha-Delaney A12 effect size, and Holm's correction for
// several comparisons. Plain functions of vectors of doubles; the
// references their tests check them against are in
// tests/master/seed_statistics_test.cc.
#pragma once

#include <span>
#include <vector>

namespace molecube {

double Mean(std::span<const double> values);
double Median(std::span<const double> values);
double SampleStandardDeviation(std::span<const double> values);  // n - 1 in the denominator

// Student's t distribution with `dof` degrees of freedom: its CDF, and the
// quantile q with CDF(q) = p (0 < p < 1), to about 1e-12.
double StudentTCdf(double t, double dof);
double StudentTQuantile(double p, double dof);

struct Interval {
  double low = 0, high = 0;  // NaN for fewer than two values
};
// The mean's `level` confidence interval: mean -+ t * s / sqrt(n).
Interval MeanConfidenceInterval(std::span<const double> values, double level = 0.95);

struct MannWhitney {
  double u = 0;        // U of the first sample: pairs (a, b) with a > b, ties counted 1/2
  double p_value = 1;  // two-sided
  bool exact = false;  // from the exact distribution (small samples), else normal
};
// Two independent samples. For n1 * n2 <= 400 (up to 20 seeds a side) the
// exact permutation p of the rank sum, ties kept at their midranks; above,
// the normal approximation with the tie correction and a continuity
// correction of 1/2.
MannWhitney MannWhitneyU(std::span<const double> a, std::span<const double> b);

// P(A > B) + P(A = B) / 2 for a draw A of `a` and B of `b`: 0.5 is no
// effect; Vargha and Delaney call 0.56, 0.64 and 0.71 small, medium, large.
double VarghaDelaneyA12(std::span<const double> a, std::span<const double> b);

// Holm's step-down adjustment of p-values (same order as given).
std::vector<double> HolmAdjusted(std::span<const double> p_values);

}  // namespace molecube
