// Property tests of the genetic operators over 10,000 random parents each
// (fixed seeds): every child is valid and within the limits, and each
// operator changes exactly what it says and nothing else.
#include "master/evolution/operators.h"

#include <algorithm>
#include <functional>
#include <tuple>

#include <gtest/gtest.h>

#include "common/directive.h"
#include "common/lattice.h"
#include "common/random_creature.h"

namespace molecube {
namespace {

constexpr int kTrials = 10000;

OperatorContext PaperContext() {
  OperatorContext ctx;
  ctx.limits = {8, 30, 4};
  return ctx;
}

// A module as the operators must preserve it: everything but the child mask.
using ModuleKey = std::tuple<int, int, std::vector<int>>;

ModuleKey KeyOf(const Module& m) {
  return {static_cast<int>(m.type), m.orientation, std::vector<int>(m.gene.begin(), m.gene.end())};
}

std::vector<ModuleKey> Multiset(const Genome& g) {
  std::vector<ModuleKey> keys;
  for (const Module& m : g.modules)
    keys.push_back(KeyOf(m));
  std::sort(keys.begin(), keys.end());
  return keys;
}

bool IsSubMultiset(const Genome& part, const Genome& whole) {
  const auto p = Multiset(part);
  const auto w = Multiset(whole);
  return std::includes(w.begin(), w.end(), p.begin(), p.end());
}

bool SameBody(const Genome& a, const Genome& b) {
  if (a.modules.size() != b.modules.size())
    return false;
  for (size_t i = 0; i < a.modules.size(); ++i) {
    if (a.modules[i].type != b.modules[i].type ||
        a.modules[i].orientation != b.modules[i].orientation ||
        a.modules[i].child_mask != b.modules[i].child_mask) {
      return false;
    }
  }
  return true;
}

int ChangedDirectives(const Genome& a, const Genome& child) {
  int changed = 0;
  for (size_t i = 0; i < a.modules.size(); ++i) {
    changed += a.modules[i].gene != child.modules[i].gene ? 1 : 0;
  }
  return changed;
}

using Check = std::function<void(const Genome& a, const Genome& b, const Genome& child)>;

// Runs the operator on kTrials random parent pairs (sizes uniform in the
// limits) and checks every child; returns the share that was achievable.
double RunTrials(OperatorKind op, uint64_t seed, const Check& check,
                 const OperatorContext& ctx = PaperContext()) {
  Rng rng(seed);
  const RandomCreatureOptions options{ctx.limits, ctx.controller, 0.1};
  int achieved = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Genome a = RandomCreature(options, rng);
    const Genome b = RandomCreature(options, rng);
    const Child child = ApplyOperator(op, a, b, ctx, rng);
    if (!child)
      continue;
    ++achieved;
    const Validity v = CheckGenome(*child, ctx.limits, ctx.controller);
    EXPECT_TRUE(v.ok()) << OperatorName(op) << " trial " << trial << ": " << v.Message();
    check(a, b, *child);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << OperatorName(op) << " failed at trial " << trial;
      break;
    }
  }
  return static_cast<double>(achieved) / kTrials;
}

TEST(Operators, AddLeafAddsExactlyOneModule) {
  const double achieved = RunTrials(OperatorKind::kAddLeaf, 1, [](auto& a, auto&, auto& child) {
    ASSERT_EQ(child.modules.size(), a.modules.size() + 1);
    ASSERT_TRUE(IsSubMultiset(a, child));
  });
  EXPECT_GT(achieved, 0.9);  // only parents already at 30 modules cannot grow
}

TEST(Operators, RemoveLeafRemovesExactlyOneModule) {
  const double achieved = RunTrials(OperatorKind::kRemoveLeaf, 2, [](auto& a, auto&, auto& child) {
    ASSERT_EQ(child.modules.size() + 1, a.modules.size());
    ASSERT_TRUE(IsSubMultiset(child, a));
  });
  EXPECT_GT(achieved, 0.9);  // only parents at 8 modules cannot shrink
}

TEST(Operators, RemoveBranchShrinksWithinLimits) {
  const double achieved =
      RunTrials(OperatorKind::kRemoveBranch, 3, [](auto& a, auto&, auto& child) {
        ASSERT_LT(child.modules.size(), a.modules.size());
        ASSERT_TRUE(IsSubMultiset(child, a));
      });
  EXPECT_GT(achieved, 0.9);
}

TEST(Operators, MoveBranchKeepsEveryModuleAndDirective) {
  const double achieved = RunTrials(OperatorKind::kMoveBranch, 4, [](auto& a, auto&, auto& child) {
    ASSERT_EQ(Multiset(child), Multiset(a));
    ASSERT_NE(child, a);
  });
  EXPECT_GT(achieved, 0.9);
}

TEST(Operators, SwapBranchesKeepsEveryModuleAndDirective) {
  const double achieved =
      RunTrials(OperatorKind::kSwapBranches, 5, [](auto& a, auto&, auto& child) {
        ASSERT_EQ(Multiset(child), Multiset(a));
      });
  EXPECT_GT(achieved, 0.5);
}

TEST(Operators, SwapNeverPairsABranchWithItsAncestor) {
  // In a straight chain every branch contains every branch below it: there
  // is no pair to swap.
  Genome chain;
  for (int i = 0; i < 10; ++i) {
    Module m;
    m.child_mask = i < 9 ? 1u << kFront : 0;
    m.gene = SineGene({{0, 0, 0}, {0, 0, 0}});
    chain.modules.push_back(m);
  }
  OperatorContext ctx = PaperContext();
  ASSERT_TRUE(CheckGenome(chain, ctx.limits, ctx.controller).ok());
  Rng rng(6);
  for (int i = 0; i < 100; ++i)
    EXPECT_FALSE(SwapBranches(chain, ctx, rng).has_value());
}

TEST(Operators, ChangeMoveRedrawsOneToThreeDirectives) {
  const double achieved = RunTrials(OperatorKind::kChangeMove, 7, [](auto& a, auto&, auto& child) {
    ASSERT_TRUE(SameBody(a, child));
    const int changed = ChangedDirectives(a, child);
    ASSERT_GE(changed, 1);
    ASSERT_LE(changed, 3);
  });
  EXPECT_EQ(achieved, 1.0);
}

TEST(Operators, SmoothChangeMoveStepsEachTouchedParameterByOne) {
  const double achieved =
      RunTrials(OperatorKind::kSmoothChangeMove, 8, [](auto& a, auto&, auto& child) {
        ASSERT_TRUE(SameBody(a, child));
        const int changed = ChangedDirectives(a, child);
        ASSERT_GE(changed, 1);
        ASSERT_LE(changed, 3);
        for (size_t m = 0; m < a.modules.size(); ++m) {
          int touched = 0;
          const Gene& before = a.modules[m].gene;
          const Gene& after = child.modules[m].gene;
          for (int v = 0; v < before.size(); ++v) {
            if (before[v] == after[v])
              continue;
            ++touched;
            ASSERT_EQ(std::abs(before[v] - after[v]), 1);
          }
          ASSERT_LE(touched, 1) << "module " << m;
        }
      });
  EXPECT_EQ(achieved, 1.0);
}

TEST(Operators, SmoothChangeMoveStaysInRangeAtTheEdges) {
  OperatorContext ctx = PaperContext();
  ctx.limits = {1, 30, 4};
  Genome single;
  Module m;
  m.gene = SineGene({{32, -12, 63}, {-32, 12, 0}});  // every parameter at an edge
  single.modules.push_back(m);
  Rng rng(9);
  for (int i = 0; i < 1000; ++i) {
    const Child child = SmoothChangeMove(single, ctx, rng);
    ASSERT_TRUE(child.has_value());
    ASSERT_TRUE(CheckGenome(*child, ctx.limits, ctx.controller).ok());
  }
}

TEST(Operators, BranchSwapTakesModulesFromBothParents) {
  const double achieved =
      RunTrials(OperatorKind::kBranchSwap, 10, [](auto& a, auto& b, auto& child) {
        const auto keys_a = Multiset(a);
        const auto keys_b = Multiset(b);
        for (const ModuleKey& k : Multiset(child)) {
          ASSERT_TRUE(std::binary_search(keys_a.begin(), keys_a.end(), k) ||
                      std::binary_search(keys_b.begin(), keys_b.end(), k));
        }
        ASSERT_EQ(KeyOf(child.modules[0]), KeyOf(a.modules[0])) << "the root is never swapped";
      });
  EXPECT_GT(achieved, 0.5);
}

TEST(Operators, AddBranchGraftsOntoTheWholeFirstParent) {
  const double achieved =
      RunTrials(OperatorKind::kAddBranch, 11, [](auto& a, auto& b, auto& child) {
        ASSERT_GT(child.modules.size(), a.modules.size());
        ASSERT_TRUE(IsSubMultiset(a, child));
        ASSERT_LE(child.modules.size() - a.modules.size(), b.modules.size());
        const auto keys_a = Multiset(a);
        const auto keys_b = Multiset(b);
        for (const ModuleKey& k : Multiset(child)) {
          ASSERT_TRUE(std::binary_search(keys_a.begin(), keys_a.end(), k) ||
                      std::binary_search(keys_b.begin(), keys_b.end(), k));
        }
      });
  EXPECT_GT(achieved, 0.3);
}

TEST(Operators, NotAchievableAtTheLimits) {
  OperatorContext ctx = PaperContext();
  ctx.limits = {8, 8, 4};
  Rng rng(12);
  const RandomCreatureOptions options{ctx.limits, ctx.controller, 0.0};
  const Genome a = RandomCreature(8, options, rng);
  EXPECT_FALSE(AddLeaf(a, ctx, rng).has_value());
  EXPECT_FALSE(RemoveLeaf(a, ctx, rng).has_value());
  EXPECT_FALSE(RemoveBranch(a, ctx, rng).has_value());
  EXPECT_FALSE(AddBranch(a, a, ctx, rng).has_value());
}

TEST(Operators, FallbackChangesOneDirectiveOfTheFirstParent) {
  OperatorContext ctx = PaperContext();
  Rng rng(13);
  const RandomCreatureOptions options{ctx.limits, ctx.controller, 0.0};
  for (int i = 0; i < 1000; ++i) {
    const Genome a = RandomCreature(options, rng);
    const Genome child = DirectiveFallback(a, ctx, rng);
    ASSERT_TRUE(SameBody(a, child));
    ASSERT_EQ(ChangedDirectives(a, child), 1);
  }
}

TEST(Operators, SameRngSameChild) {
  OperatorContext ctx = PaperContext();
  const RandomCreatureOptions options{ctx.limits, ctx.controller, 0.0};
  Rng parents(14);
  const Genome a = RandomCreature(options, parents);
  const Genome b = RandomCreature(options, parents);
  for (int i = 0; i < kOperatorCount; ++i) {
    Rng r1(99), r2(99);
    EXPECT_EQ(ApplyOperator(OperatorAt(i), a, b, ctx, r1),
              ApplyOperator(OperatorAt(i), a, b, ctx, r2))
        << OperatorName(OperatorAt(i));
  }
}

}  // namespace
}  // namespace molecube
