// The editable tree: a genome goes in and comes out unchanged; cuts and
// grafts rebuild the pre-order and the child masks.
#include "master/evolution/editable_body.h"

#include <gtest/gtest.h>

#include "common/random_creature.h"

namespace molecube {
namespace {

TEST(EditableBody, RoundTripsRandomCreatures) {
  Rng rng(1);
  RandomCreatureOptions options;
  options.passive_fraction = 0.2;
  for (int i = 0; i < 2000; ++i) {
    const Genome g = RandomCreature(options, rng);
    const EditableBody body(g);
    ASSERT_EQ(body.ToGenome(), g);
    ASSERT_EQ(body.AttachedNodes().size(), g.modules.size());
    ASSERT_EQ(body.BranchSize(EditableBody::kRoot), static_cast<int>(g.modules.size()));
  }
}

TEST(EditableBody, DetachAndAttachMoveABranch) {
  // root with a child in front (which has a child in front) and one above.
  Genome g;
  g.modules.resize(4);
  g.modules[0].child_mask = (1u << kFront) | (1u << kUp);
  g.modules[1].child_mask = 1u << kFront;
  EditableBody body(g);
  EXPECT_EQ(body.child(0, kFront), 1);
  EXPECT_EQ(body.child(0, kUp), 3);
  EXPECT_EQ(body.Leaves(), (std::vector<int>{2, 3}));
  EXPECT_TRUE(body.InBranch(2, 1));
  EXPECT_FALSE(body.InBranch(3, 1));
  body.Detach(1);
  EXPECT_EQ(body.ToGenome().modules.size(), 2u);
  body.Attach(1, 0, kRight);
  const Genome moved = body.ToGenome();
  ASSERT_EQ(moved.modules.size(), 4u);
  EXPECT_EQ(moved.modules[0].child_mask, (1u << kUp) | (1u << kRight));
  EXPECT_EQ(moved.modules[1].child_mask, 0);             // the one above, first in face order
  EXPECT_EQ(moved.modules[2].child_mask, 1u << kFront);  // the moved branch
}

TEST(EditableBody, FreeSlotsAvoidOccupiedCellsAndTheParentFace) {
  Genome chain;
  chain.modules.resize(2);
  chain.modules[0].child_mask = 1u << kFront;
  const EditableBody body(chain);
  const std::vector<Slot> slots = body.FreeSlots(4);
  for (const Slot& s : slots) {
    EXPECT_FALSE(s.module == 0 && s.face == kFront);  // taken
    EXPECT_FALSE(s.module == 1 && s.face == kBack);   // points back at the parent
  }
  EXPECT_EQ(slots.size(), 5u + 5u);  // each module: every face but the one towards the other
}

}  // namespace
}  // namespace molecube
