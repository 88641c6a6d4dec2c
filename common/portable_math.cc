#include "common/portable_math.h"

#include <cmath>

namespace molecube::portable {

namespace {

// pi/2 in three parts (Cody and Waite): the first two have 33 significant
// bits, so k * part is exact for |k| < 2^20 and the reduction loses nothing.
constexpr double kHalfPi1 = 0x1.921fb54400000p+0;
constexpr double kHalfPi2 = 0x1.0b4611a600000p-34;
constexpr double kHalfPi3 = 0x1.3198a2e037073p-69;
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
constexpr double kHalfPi = 0x1.921fb54442d18p+0;
constexpr double kPi = 0x1.921fb54442d18p+1;

// Taylor series on |r| <= pi/4, by Horner in z = r^2. The last term left out
// is below 1e-19 of the result.
double SinKernel(double r) {
  const double z = r * r;
  const double p =
      -1.0 / 6 +
      z * (1.0 / 120 +
           z * (-1.0 / 5040 + z * (1.0 / 362880 + z * (-1.0 / 39916800 +
                                                       z * (1.0 / 6227020800 +
                                                            z * (-1.0 / 1307674368000 +
                                                                 z * (1.0 / 355687428096000)))))));
  return r + r * z * p;
}

double CosKernel(double r) {
  const double z = r * r;
  const double p =
      -1.0 / 2 +
      z * (1.0 / 24 +
           z * (-1.0 / 720 +
                z * (1.0 / 40320 +
                     z * (-1.0 / 3628800 +
                          z * (1.0 / 479001600 +
                               z * (-1.0 / 87178291200 + z * (1.0 / 20922789888000 +
                                                              z * (-1.0 / 6402373705728000))))))));
  return 1.0 + z * p;
}

// x = k * pi/2 + r with |r| <= pi/4 (about); returns r and k mod 4.
double Reduce(double x, int* quadrant) {
  const double k = std::nearbyint(x * kTwoOverPi);
  *quadrant = static_cast<int>(static_cast<long long>(k) & 3);
  return ((x - k * kHalfPi1) - k * kHalfPi2) - k * kHalfPi3;
}

// Series of atan on |t| <= tan(pi/16) ~ 0.199: the first term left out,
// t^29 / 29, is below 1e-21 of t.
double AtanKernel(double t) {
  const double z = t * t;
  double p = -1.0 / 27;
  for (int n = 25; n >= 3; n -= 2)
    p = (n % 4 == 1 ? 1.0 : -1.0) / n + z * p;
  return t + t * z * p;
}

}  // namespace

namespace {

// sin(k * pi/2 + r) for k mod 4 = quadrant; cos(x) = sin(x + pi/2) is the
// next quadrant.
double SinOfQuadrant(double r, int quadrant) {
  switch (quadrant & 3) {
    case 0:
      return SinKernel(r);
    case 1:
      return CosKernel(r);
    case 2:
      return -SinKernel(r);
    default:
      return -CosKernel(r);
  }
}

}  // namespace

double Sin(double x) {
  if (!std::isfinite(x))
    return std::nan("");
  int q;
  const double r = Reduce(x, &q);
  return SinOfQuadrant(r, q);
}

double Cos(double x) {
  if (!std::isfinite(x))
    return std::nan("");
  int q;
  const double r = Reduce(x, &q);
  return SinOfQuadrant(r, q + 1);
}

double Tan(double x) {
  return Sin(x) / Cos(x);
}

double Atan(double x) {
  if (std::isnan(x))
    return x;
  if (std::isinf(x))
    return x > 0 ? kHalfPi : -kHalfPi;
  if (std::abs(x) > 1)
    return (x > 0 ? kHalfPi : -kHalfPi) - Atan(1 / x);
  // atan(x) = 2 atan(x / (1 + sqrt(1 + x^2))), twice: |t| <= tan(pi/16).
  double t = x;
  for (int i = 0; i < 2; ++i)
    t = t / (1 + std::sqrt(1 + t * t));
  return 4 * AtanKernel(t);
}

double Atan2(double y, double x) {
  if (std::isnan(x) || std::isnan(y))
    return std::nan("");
  if (x > 0)
    return Atan(y / x);
  if (x < 0)
    return std::signbit(y) ? Atan(y / x) - kPi : Atan(y / x) + kPi;
  if (y == 0)
    return std::signbit(x) ? (std::signbit(y) ? -kPi : kPi) : y;
  return y > 0 ? kHalfPi : -kHalfPi;
}

}  // namespace molecube::portable
