#include "worker/sim/fitness.h"

#include <cmath>

namespace molecube::sim {

double LocomotionFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                         const SimConfig& config) {
  const double dx = (end.x() - start.x()) / config.module_size_m;
  const double dy = (end.y() - start.y()) / config.module_size_m;
  // The paper prints "+ 0.5 |x_i - x|" but rewards "the less side
  // deviation": the deviation is subtracted.
  return dy - config.lateral_weight * std::abs(dx);
}

}  // namespace molecube::sim
