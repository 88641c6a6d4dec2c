// The outcome of one evaluation: the C++ mirror of
// molecube.v1.EvaluationResult. A plain value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace molecube {

enum class EvalStatus {
  kOk = 1,        // simulated to the end
  kUnstable = 2,  // the physics blew up; ranks below every OK result
  kInvalid = 3,   // not a valid creature; nothing simulated
};

// "OK", "UNSTABLE", "INVALID" (the schema's enum names).
const char* StatusName(EvalStatus status);

struct EvaluationResult {
  double fitness = 0.0;  // paper eq. 2, module units; 0 unless OK
  EvalStatus status = EvalStatus::kInvalid;
  std::string reason;       // why not OK; "" when OK
  uint32_t steps = 0;       // physics steps simulated
  double wall_ms = 0.0;     // not deterministic
  double dx_modules = 0.0;  // centre-of-mass displacement over the motion phase
  double dy_modules = 0.0;
  std::string worker;  // who simulated it; not deterministic
  // Robust fitness (common/trials.h): an aggregated result keeps its
  // trials' results here, in trial order; a single trial's result has none.
  std::vector<EvaluationResult> trials;
  // Equal physics: everything but the wall time, the worker and the trials
  // (each trial is compared on its own).
  bool SameOutcome(const EvaluationResult& other) const;
};

}  // namespace molecube
