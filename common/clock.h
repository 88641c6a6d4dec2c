// Time behind a seam: the master's worker pool and the worker's service read
// heartbeats, liveness, deadlines and progress from Clock::Now(), so unit
// tests drive them with a fake clock (tests/master/fake_transport.h,
// tests/worker/fake_master.h) instead of sleeping.
#pragma once

#include <chrono>

namespace molecube {

using SteadyTime = std::chrono::steady_clock::time_point;

class Clock {
 public:
  virtual ~Clock() = default;
  virtual SteadyTime Now() const = 0;
};

// std::chrono::steady_clock.
class SteadyClock : public Clock {
 public:
  SteadyTime Now() const override { return std::chrono::steady_clock::now(); }
};

}  // namespace molecube
