// Trigonometry that gives the same bits on every machine, for what feeds
// the simulation (the directives, the trial slopes, gravity). glibc picks
// FMA variants of sin, cos, exp, tan, atan at run time on CPUs that have
// FMA, and they differ from the plain ones in the last bit: measured here
// on 2 million arguments in [-40, 40], 1358 sines, 1342 cosines and 1412
// exponentials differ (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA against
// the default; docs/reliability.md). These use only +, -, *, / and sqrt,
// which IEEE 754 rounds exactly, with contraction to FMA off (CMake), so
// the result is a function of the argument alone.
//
// Accuracy: within a few ulp of the true value for |x| < 1e5 (tested against
// the C library); beyond that the range reduction loses bits, deterministically.
#pragma once

namespace molecube::portable {

double Sin(double x);
double Cos(double x);
double Tan(double x);
double Atan(double x);
double Atan2(double y, double x);

}  // namespace molecube::portable
