#include "common/rng.h"

namespace molecube {

namespace {

// SplitMix64's finalizer: spreads nearby (seed, stream) pairs over the
// whole seed space so streams do not start correlated.
uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

Rng Rng::ForStream(uint64_t seed, uint64_t stream) {
  return Rng(Mix(Mix(seed) ^ Mix(~stream)));
}

int64_t Rng::UniformInt(int64_t low, int64_t high) {
  assert(low <= high);
  const uint64_t span = static_cast<uint64_t>(high) - static_cast<uint64_t>(low);
  if (span == UINT64_MAX)
    return static_cast<int64_t>(NextU64());
  const uint64_t range = span + 1;
  // Rejection sampling: draws past the largest multiple of range would bias
  // the low values.
  const uint64_t limit = UINT64_MAX - (UINT64_MAX % range + 1) % range;
  uint64_t draw;
  do {
    draw = NextU64();
  } while (draw > limit);
  return static_cast<int64_t>(static_cast<uint64_t>(low) + draw % range);
}

double Rng::UniformReal() {
  return static_cast<double>(NextU64() >> 11) * 0x1.0p-53;
}

}  // namespace molecube
