// The dispatcher's time, behind a seam: heartbeats, liveness, deadlines and
// progress all read Clock::Now(), so unit tests drive them with a fake clock
// (tests/master/fake_transport.h) instead of sleeping.
#pragma once

#include <chrono>

#include "master/dispatch/scheduler.h"

namespace molecube {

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
