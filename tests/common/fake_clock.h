// A clock for unit tests of the parts that read time through common/clock.h
// (the worker pool, the worker's service): it moves only when the test, or
// a fake transport on the test's behalf, advances it. Thread-safe: the code
// under test may read it on another thread.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

#include "common/clock.h"

namespace molecube::testing {

// Now() is a fixed start plus what was advanced.
class FakeClock : public Clock {
 public:
  SteadyTime Now() const override {
    return SteadyTime{} + std::chrono::hours(1) + std::chrono::nanoseconds(offset_ns_.load());
  }
  void Advance(std::chrono::milliseconds by) {
    offset_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(by).count();
  }

 private:
  std::atomic<int64_t> offset_ns_{0};
};

}  // namespace molecube::testing
