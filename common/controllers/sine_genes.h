// SINE (paper eq. 1): a molecube's gene is its directive, K sine terms of
// (amplitude, frequency, phase) steps; DirectiveSpec gives K, the step
// sizes and the ranges. The target velocity is common/directive.h's
// TargetVelocity; the runtime is worker/sim/controllers/sine_controller.cc.
#pragma once

#include "common/controller.h"

namespace molecube {

const ControllerGenes& SineGenes();

}  // namespace molecube
