// The genetic operators of the paper (docs/model.md, "Evolution"): crossover
// between two creatures and mutation of one. Each is a pure function of its
// parent(s), the context and an explicit Rng: it returns a valid child, or
// nullopt when the operation is not achievable (no suitable branch, face or
// size within ctx.attempts random tries). Controller genes travel with
// their modules. Parents must be valid under ctx.limits and ctx.controller.
// Thread-safe (no shared state).
#pragma once

#include <optional>

#include "common/controller.h"
#include "common/genome.h"
#include "common/rng.h"
#include "common/validity.h"
#include "master/evolution/operator_kind.h"

namespace molecube {

struct OperatorContext {
  BodyLimits limits;
  ControllerChoice controller = DefaultController();  // the genes every creature carries
  double passive_fraction = 0.0;                      // for new modules (add leaf)
  int attempts = 8;                                   // random tries before "not achievable"
};

using Child = std::optional<Genome>;

// Crossover. `a` is the creature changed, `b` the donor of a branch.
// A random branch of `a` (not the root) replaced by a copy of a random
// branch of `b` (the whole of `b` included) on the same face.
Child BranchSwap(const Genome& a, const Genome& b, const OperatorContext& ctx, Rng& rng);
// A copy of a random branch of `b` grafted on a random free face of `a`.
Child AddBranch(const Genome& a, const Genome& b, const OperatorContext& ctx, Rng& rng);

// Mutation.
// 1-3 distinct molecubes get a newly drawn gene (different from the old one),
// drawn as the controller draws its random genes.
Child ChangeMove(const Genome& a, const OperatorContext& ctx, Rng& rng);
// 1-3 distinct molecubes get one gene value (for SINE: amplitude, frequency
// or phase of one term) moved by exactly one step, staying in range.
Child SmoothChangeMove(const Genome& a, const OperatorContext& ctx, Rng& rng);
// A new random module on a random free face.
Child AddLeaf(const Genome& a, const OperatorContext& ctx, Rng& rng);
// A random leaf (not the root) removed.
Child RemoveLeaf(const Genome& a, const OperatorContext& ctx, Rng& rng);
// A random branch (not the root) removed, if what remains is large enough.
Child RemoveBranch(const Genome& a, const OperatorContext& ctx, Rng& rng);
// A random branch moved to another free face of the same creature.
Child MoveBranch(const Genome& a, const OperatorContext& ctx, Rng& rng);
// Two branches of the same creature, neither inside the other, trade places.
Child SwapBranches(const Genome& a, const OperatorContext& ctx, Rng& rng);

// Dispatch by kind; `b` is ignored by the mutation operators.
Child ApplyOperator(OperatorKind op, const Genome& a, const Genome& b, const OperatorContext& ctx,
                    Rng& rng);

// What replaces an operator that was not achievable: one molecube of `a`
// gets a newly drawn gene. A creature without molecubes comes back
// unchanged.
Genome DirectiveFallback(const Genome& a, const OperatorContext& ctx, Rng& rng);

}  // namespace molecube
