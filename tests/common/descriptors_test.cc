// Body descriptors on hand-made bodies whose values are known by counting,
// and their ranges on many random creatures (a fixed seed).
#include "common/descriptors.h"

#include <gtest/gtest.h>

#include "common/lattice.h"
#include "common/random_creature.h"
#include "common/rng.h"

namespace molecube {
namespace {

// A body from its child masks in pre-order (faces: lattice.h).
Genome Body(std::initializer_list<int> masks) {
  Genome g;
  for (int mask : masks) {
    Module m;
    m.child_mask = static_cast<uint8_t>(mask);
    g.modules.push_back(m);
  }
  return g;
}
constexpr int F(Face f) {
  return 1 << f;
}

struct Expected {
  int modules, limbs, leaves, longest;
  double branching, proportion, symmetry;
};

void ExpectDescriptors(const Genome& g, const Expected& e, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(ModuleCount(g), e.modules);
  EXPECT_EQ(LimbCount(g), e.limbs);
  EXPECT_EQ(LeafCount(g), e.leaves);
  EXPECT_EQ(LongestLimb(g), e.longest);
  EXPECT_DOUBLE_EQ(Branching(g), e.branching);
  EXPECT_DOUBLE_EQ(Proportion(g), e.proportion);
  EXPECT_DOUBLE_EQ(Symmetry(g), e.symmetry);
}

TEST(Descriptors, HandMadeBodies) {
  ExpectDescriptors(Body({0}), {1, 0, 1, 0, 0, 1, 1}, "one module");
  // Three in a row along +y: symmetric about x = 0, a 1x3x1 box.
  ExpectDescriptors(Body({F(kFront), F(kFront), 0}), {3, 1, 1, 2, 0, 1.0 / 3, 1}, "chain");
  // A plus sign: four one-module limbs; the root is the one branching module
  // of the two a 5-module tree can have.
  ExpectDescriptors(Body({F(kFront) | F(kBack) | F(kLeft) | F(kRight), 0, 0, 0, 0}),
                    {5, 4, 4, 1, 0.5, 1.0 / 3, 1}, "plus");
  // An L: (0,0,0), (0,1,0), (1,1,0); no upright mirror plane.
  ExpectDescriptors(Body({F(kFront), F(kRight), 0}), {3, 1, 1, 2, 0, 0.5, 0}, "L");
  // A T: one limb that forks left and right; mirror about x = 0.
  ExpectDescriptors(Body({F(kFront), F(kLeft) | F(kRight), 0, 0}), {4, 1, 2, 2, 1, 1.0 / 3, 1},
                    "T");
  // A tower of two and a limb of one: (0,0,0), (0,0,1), (1,0,0); a 2x1x2 box,
  // all of it on the plane y = 0, so symmetric about it.
  ExpectDescriptors(Body({F(kUp) | F(kRight), 0, 0}), {3, 2, 2, 1, 1, 0.5, 1}, "corner");
}

TEST(Descriptors, NamesRoundTrip) {
  for (int i = 0; i < kDescriptorCount; ++i) {
    const Descriptor d = static_cast<Descriptor>(i);
    EXPECT_EQ(DescriptorByName(DescriptorName(d)), d);
  }
  EXPECT_FALSE(DescriptorByName("height"));
  EXPECT_EQ(DescriptorValue(Descriptor::kLimbCount, Body({F(kFront) | F(kBack), 0, 0})), 2);
}

TEST(Descriptors, RandomCreaturesStayInTheirRanges) {
  Rng rng(17);
  RandomCreatureOptions options;
  options.limits.max_modules = 30;
  options.passive_fraction = 0.3;
  for (int i = 0; i < 500; ++i) {
    const Genome g = RandomCreature(1 + i % 30, options, rng);
    const int m = ModuleCount(g);
    ASSERT_EQ(m, 1 + i % 30);
    EXPECT_LE(LimbCount(g), kFaceCount);
    EXPECT_EQ(LimbCount(g) == 0, m == 1);
    EXPECT_GE(LeafCount(g), 1);
    EXPECT_LE(LongestLimb(g), m - 1);
    EXPECT_GE(LeafCount(g), LimbCount(g));  // each limb ends in a leaf of its own
    EXPECT_EQ(LongestLimb(g) >= 1, m > 1);
    EXPECT_GE(Branching(g), 0);
    EXPECT_LE(Branching(g), 1);
    EXPECT_GT(Proportion(g), 0);
    EXPECT_LE(Proportion(g), 1);
    EXPECT_GE(Symmetry(g), 0);
    EXPECT_LE(Symmetry(g), 1);
  }
}

}  // namespace
}  // namespace molecube
