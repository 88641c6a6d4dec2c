// One test per invalid-genome reason, on hand-built bodies, plus what a
// valid creature looks like.
#include "common/validity.h"

#include <set>

#include <gtest/gtest.h>

#include "common/directive.h"
#include "common/random_creature.h"

namespace molecube {
namespace {

Module Cube(uint8_t mask, uint8_t orientation = 0) {
  Module m;
  m.orientation = orientation;
  m.child_mask = mask;
  m.gene = SineGene({{8, 4, 0}, {0, 0, 0}});
  return m;
}

Module Passive(uint8_t mask) {
  Module m;
  m.type = ModuleType::kPassive;
  m.child_mask = mask;
  return m;
}

Validity Check(const Genome& g, BodyLimits limits = {1, 30, 4}) {
  return CheckGenome(g, limits, DefaultController());
}

// A chain root -> front -> front.
Genome Chain3() {
  return Genome{{Cube(0b000001), Cube(0b000001), Cube(0)}};
}

TEST(Validity, ValidCreatures) {
  EXPECT_TRUE(Check(Chain3()).ok());
  EXPECT_TRUE(Check(Genome{{Cube(0)}}).ok());
  RandomCreatureOptions options;
  options.passive_fraction = 0.3;
  Rng rng(7);
  for (int i = 0; i < 500; ++i) {
    const Genome g = RandomCreature(options, rng);
    ASSERT_TRUE(Check(g).ok()) << Check(g).Message();
  }
}

TEST(Validity, EmptyBody) {
  EXPECT_EQ(Check(Genome{}).reason, InvalidReason::kEmptyBody);
}

TEST(Validity, ReservedModuleType) {
  Genome g = Chain3();
  g.modules[1].type = static_cast<ModuleType>(5);
  EXPECT_EQ(Check(g).reason, InvalidReason::kReservedModuleType);
}

TEST(Validity, BadOrientation) {
  Genome g = Chain3();
  g.modules[2].orientation = 4;
  EXPECT_EQ(Check(g).reason, InvalidReason::kBadOrientation);
  Genome p{{Passive(0)}};
  p.modules[0].orientation = 1;
  EXPECT_EQ(Check(p).reason, InvalidReason::kBadOrientation);
}

TEST(Validity, UnusedBitsSet) {
  Genome g = Chain3();
  g.modules[2].child_mask = 0x40;
  EXPECT_EQ(Check(g).reason, InvalidReason::kUnusedBitsSet);
}

TEST(Validity, TruncatedTree) {
  Genome g = Chain3();
  g.modules[2].child_mask = 0b000001;  // asks for a 4th module
  EXPECT_EQ(Check(g).reason, InvalidReason::kTruncatedTree);
}

TEST(Validity, TrailingModules) {
  Genome g = Chain3();
  g.modules[1].child_mask = 0;  // the 3rd module hangs off nothing
  EXPECT_EQ(Check(g).reason, InvalidReason::kTrailingModules);
}

TEST(Validity, FaceTowardsParent) {
  // Child on the root's front face has a child on its back face: the root's cell.
  Genome g{{Cube(0b000001), Cube(0b000010), Cube(0)}};
  const Validity v = Check(g);
  EXPECT_EQ(v.reason, InvalidReason::kFaceTowardsParent);
  EXPECT_NE(v.detail.find("module 1"), std::string::npos) << v.detail;
}

TEST(Validity, CellCollision) {
  // A ring: front, right, back, left returns to the root's cell.
  Genome g{{Cube(0b000001), Cube(0b100000), Cube(0b000010), Cube(0b010000), Cube(0)}};
  const Validity v = Check(g);
  EXPECT_EQ(v.reason, InvalidReason::kCellCollision);
  EXPECT_NE(v.detail.find("(0, 0, 0)"), std::string::npos) << v.detail;
}

TEST(Validity, TooFewAndTooManyModules) {
  EXPECT_EQ(Check(Chain3(), {4, 30, 4}).reason, InvalidReason::kTooFewModules);
  EXPECT_EQ(Check(Chain3(), {1, 2, 4}).reason, InvalidReason::kTooManyModules);
}

TEST(Validity, TooManyConnections) {
  // A root with children on 5 faces.
  Genome g{{Cube(0b111101), Cube(0), Cube(0), Cube(0), Cube(0), Cube(0)}};
  EXPECT_EQ(Check(g).reason, InvalidReason::kTooManyConnections);
  EXPECT_TRUE(Check(g, {1, 30, 5}).ok());
}

TEST(Validity, WrongTermCount) {
  Genome g = Chain3();
  g.modules[1].gene = SineGene({SineTermAt(g.modules[1].gene, 0)});
  EXPECT_EQ(Check(g).reason, InvalidReason::kWrongTermCount);
  Genome p{{Passive(0)}};
  p.modules[0].gene = SineGene({{1, 1, 1}});
  EXPECT_EQ(Check(p).reason, InvalidReason::kWrongTermCount);
}

TEST(Validity, DirectiveOutOfRange) {
  for (SineTerm bad : {SineTerm{33, 0, 0}, SineTerm{-33, 0, 0}, SineTerm{0, 13, 0},
                       SineTerm{0, -13, 0}, SineTerm{0, 0, 64}, SineTerm{0, 0, -1}}) {
    Genome g = Chain3();
    g.modules[2].gene = SineGene({SineTermAt(g.modules[2].gene, 0), bad});
    const Validity v = Check(g);
    EXPECT_EQ(v.reason, InvalidReason::kDirectiveOutOfRange);
    EXPECT_NE(v.detail.find("module 2"), std::string::npos) << v.detail;
  }
  Genome edge = Chain3();
  edge.modules[0].gene = SineGene({{32, 12, 63}, {-32, -12, 0}});
  EXPECT_TRUE(Check(edge).ok());
}

TEST(Validity, EveryReasonHasADistinctName) {
  std::set<std::string> names;
  for (int r = 0; r <= static_cast<int>(InvalidReason::kControllerMismatch); ++r) {
    names.insert(ReasonName(static_cast<InvalidReason>(r)));
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(InvalidReason::kControllerMismatch) + 1);
}

}  // namespace
}  // namespace molecube
