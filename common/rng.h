// The project's random numbers: a 64-bit Mersenne Twister (its output is
// fixed by the C++ standard) with our own distributions, since std::
// distributions differ between standard libraries and would break
// reproducibility across machines. One Rng per stream; never global.
// Thread-compatible.
#pragma once

#include <cassert>
#include <cstdint>
#include <random>
#include <span>

namespace molecube {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  // The independent stream number `stream` of a seed, e.g. (seed, generation).
  static Rng ForStream(uint64_t seed, uint64_t stream);

  uint64_t NextU64() { return engine_(); }
  // Uniform in [low, high], both included. low <= high.
  int64_t UniformInt(int64_t low, int64_t high);
  // Uniform in [0, 1), 53 random bits.
  double UniformReal();
  bool Bernoulli(double p) { return UniformReal() < p; }
  // A uniformly chosen element of a non-empty span.
  template <typename T>
  const T& Choice(std::span<const T> items) {
    assert(!items.empty());
    return items[static_cast<size_t>(UniformInt(0, static_cast<int64_t>(items.size()) - 1))];
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace molecube
