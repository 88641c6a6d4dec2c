// The CPG controller's runtime (common/controllers/cpg_genes.h has its gene).
#pragma once

#include <memory>

#include "worker/sim/controller.h"

namespace molecube::sim {

std::unique_ptr<Controller> MakeCpgController(const Genome& genome, const CreatureLayout& layout,
                                              const SimConfig& config);

}  // namespace molecube::sim
