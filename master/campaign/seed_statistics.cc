#include "master/campaign/seed_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace molecube {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of the regularized incomplete beta function,
// evaluated by the modified Lentz method; converges fast for
// x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  constexpr double kEpsilon = 1e-15;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  d = 1 / (std::fabs(d) < kTiny ? kTiny : d);
  double fraction = d;
  for (int m = 1; m <= 500; ++m) {
    // The even step, then the odd one.
    for (const double numerator : {m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                                   -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))}) {
      d = 1 + numerator * d;
      d = 1 / (std::fabs(d) < kTiny ? kTiny : d);
      c = 1 + numerator / c;
      c = std::fabs(c) < kTiny ? kTiny : c;
      fraction *= c * d;
    }
    if (std::fabs(c * d - 1) < kEpsilon)
      break;
  }
  return fraction;
}

// I_x(a, b).
double RegularizedBeta(double x, double a, double b) {
  if (x <= 0)
    return 0;
  if (x >= 1)
    return 1;
  // lgamma_r: std::lgamma writes the sign into a global (signgam).
  int sign = 0;
  const double front = std::exp(lgamma_r(a + b, &sign) - lgamma_r(a, &sign) - lgamma_r(b, &sign) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2))
    return front * BetaContinuedFraction(x, a, b) / a;
  return 1 - front * BetaContinuedFraction(1 - x, b, a) / b;
}

// Ranks of the pooled samples (1-based, ties averaged), and the sum over
// the groups of tied values of t^3 - t.
std::vector<double> PooledRanks(std::span<const double> pooled, double* tie_term) {
  std::vector<size_t> order(pooled.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    return pooled[i] < pooled[j];
  });
  std::vector<double> ranks(pooled.size());
  *tie_term = 0;
  for (size_t start = 0; start < order.size();) {
    size_t end = start;
    while (end < order.size() && pooled[order[end]] == pooled[order[start]])
      ++end;
    const double rank =
        static_cast<double>(start + 1 + end) / 2.0;  // the mean of ranks start+1 .. end
    for (size_t k = start; k < end; ++k)
      ranks[order[k]] = rank;
    const double t = static_cast<double>(end - start);
    *tie_term += t * t * t - t;
    start = end;
  }
  return ranks;
}

// The exact two-sided p of a rank sum: of all ways to pick m of the pooled
// values for the first sample, the share whose rank sum lies at least as
// far from its mean as the observed one. Ties keep their midranks, so the
// ranks are doubled to be integers; counts[k][s] is the number of ways to
// pick k of the values seen so far with doubled rank sum s.
double ExactRankSumP(const std::vector<double>& ranks, size_t m, double observed_sum) {
  std::vector<int> doubled;
  int total = 0;
  for (const double r : ranks) {
    doubled.push_back(static_cast<int>(std::lround(2 * r)));
    total += doubled.back();
  }
  std::vector<std::vector<double>> counts(m + 1,
                                          std::vector<double>(static_cast<size_t>(total) + 1));
  counts[0][0] = 1;
  for (const int r : doubled) {
    for (size_t k = m; k >= 1; --k) {
      for (int sum = total; sum >= r; --sum)
        counts[k][static_cast<size_t>(sum)] += counts[k - 1][static_cast<size_t>(sum - r)];
    }
  }
  const double mean = static_cast<double>(m) * static_cast<double>(total) /
                      static_cast<double>(ranks.size());  // of the doubled sum
  const double distance = std::fabs(2 * observed_sum - mean) - 1e-9;
  double all = 0, extreme = 0;
  for (int sum = 0; sum <= total; ++sum) {
    const double c = counts[m][static_cast<size_t>(sum)];
    all += c;
    if (std::fabs(sum - mean) >= distance)
      extreme += c;
  }
  return std::min(1.0, extreme / all);
}

}  // namespace

double Mean(std::span<const double> values) {
  if (values.empty())
    return kNaN;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double Median(std::span<const double> values) {
  if (values.empty())
    return kNaN;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const size_t mid = sorted.size() / 2;
  return sorted.size() % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
}

double SampleStandardDeviation(std::span<const double> values) {
  if (values.size() < 2)
    return kNaN;
  const double mean = Mean(values);
  double sum = 0;
  for (const double v : values)
    sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

double StudentTCdf(double t, double dof) {
  const double tail = 0.5 * RegularizedBeta(dof / (dof + t * t), dof / 2, 0.5);
  return t > 0 ? 1 - tail : tail;
}

double StudentTQuantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof > 0))
    return kNaN;
  // Bracket, then bisect to the last bits.
  double low = -1, high = 1;
  while (StudentTCdf(low, dof) > p)
    low *= 2;
  while (StudentTCdf(high, dof) < p)
    high *= 2;
  for (int i = 0; i < 200 && high - low > 1e-14 * std::max(1.0, std::fabs(high)); ++i) {
    const double mid = (low + high) / 2;
    (StudentTCdf(mid, dof) < p ? low : high) = mid;
  }
  return (low + high) / 2;
}

Interval MeanConfidenceInterval(std::span<const double> values, double level) {
  if (values.size() < 2)
    return {kNaN, kNaN};
  const double n = static_cast<double>(values.size());
  const double half =
      StudentTQuantile((1 + level) / 2, n - 1) * SampleStandardDeviation(values) / std::sqrt(n);
  const double mean = Mean(values);
  return {mean - half, mean + half};
}

MannWhitney MannWhitneyU(std::span<const double> a, std::span<const double> b) {
  MannWhitney result;
  const size_t m = a.size(), n = b.size();
  if (m == 0 || n == 0)
    return result;
  std::vector<double> pooled(a.begin(), a.end());
  pooled.insert(pooled.end(), b.begin(), b.end());
  double tie_term = 0;
  const std::vector<double> ranks = PooledRanks(pooled, &tie_term);
  const double rank_sum = std::accumulate(ranks.begin(), ranks.begin() + static_cast<long>(m), 0.0);
  result.u = rank_sum - static_cast<double>(m * (m + 1)) / 2;
  const double pairs = static_cast<double>(m * n);
  if (m * n <= 400) {
    result.p_value = ExactRankSumP(ranks, m, rank_sum);
    result.exact = true;
    return result;
  }
  const double total = static_cast<double>(m + n);
  const double variance = pairs / 12 * ((total + 1) - tie_term / (total * (total - 1)));
  if (variance <= 0)
    return result;  // every value tied: no evidence either way
  const double z = std::max(0.0, std::fabs(result.u - pairs / 2) - 0.5) / std::sqrt(variance);
  result.p_value = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
  return result;
}

double VarghaDelaneyA12(std::span<const double> a, std::span<const double> b) {
  if (a.empty() || b.empty())
    return kNaN;
  double wins = 0;
  for (const double x : a) {
    for (const double y : b)
      wins += x > y ? 1 : x == y ? 0.5 : 0;
  }
  return wins / static_cast<double>(a.size() * b.size());
}

std::vector<double> HolmAdjusted(std::span<const double> p_values) {
  const size_t count = p_values.size();
  std::vector<size_t> order(count);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    return p_values[i] < p_values[j];
  });
  std::vector<double> adjusted(count);
  double running = 0;
  for (size_t rank = 0; rank < count; ++rank) {
    const size_t i = order[rank];
    running = std::max(running, static_cast<double>(count - rank) * p_values[i]);
    adjusted[i] = std::min(1.0, running);
  }
  return adjusted;
}

}  // namespace molecube
