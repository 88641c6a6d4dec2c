#include "common/evaluation.h"

#include <cstring>

namespace molecube {

const char* StatusName(EvalStatus status) {
  switch (status) {
    case EvalStatus::kOk:
      return "OK";
    case EvalStatus::kUnstable:
      return "UNSTABLE";
    case EvalStatus::kInvalid:
      return "INVALID";
  }
  return "UNSPECIFIED";
}

namespace {
bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
}  // namespace

bool EvaluationResult::SameOutcome(const EvaluationResult& other) const {
  return SameBits(fitness, other.fitness) && status == other.status && reason == other.reason &&
         steps == other.steps && SameBits(dx_modules, other.dx_modules) &&
         SameBits(dy_modules, other.dy_modules);
}

}  // namespace molecube
