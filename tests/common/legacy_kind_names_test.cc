// Files from before the kinds were named by strings: their unquoted names
// are quoted where they stand and nowhere else, so an old file reads as it
// did and no other text changes.
#include "common/legacy_kind_names.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/config.h"
#include "common/rng.h"
#include "common/tasks/push_spec.h"
#include "common/tasks/target_spec.h"

namespace molecube {
namespace {

TEST(LegacyKindNames, QuotesTheOldNamesOfTheirOwnFieldOnly) {
  EXPECT_EQ(QuoteLegacyKindNames("task { type: PUSH }"), "task { type: \"PUSH\" }");
  EXPECT_EQ(QuoteLegacyKindNames("type:TERRAIN\n"), "type:\"TERRAIN\"\n");
  EXPECT_EQ(QuoteLegacyKindNames("type :\n  TARGET"), "type :\n  \"TARGET\"");
  EXPECT_EQ(QuoteLegacyKindNames("representation: RIGID_GROUPS"),
            "representation: \"RIGID_GROUPS\"");
  EXPECT_EQ(QuoteLegacyKindNames("representation: PUSH"), "representation: PUSH");  // not its name
  for (const std::string unchanged : {
           "type: \"PUSH\"",               // already a string
           "type: SWIM",                   // never a legacy name: refused later, by name
           "type: PUSHY",                  // a longer word
           "kind: ROUGH",                  // another field's enum
           "name: PUSH",                   // another field
           "# type: PUSH",                 // a comment
           "name: \"type: PUSH\"",         // inside a string
           "name: 'type: PUSH' x: 1",      // inside a single-quoted string
           "name: \"a \\\" type: PUSH\"",  // after an escaped quote, still inside
           "subtype: PUSH",                // a field that ends in "type"
       }) {
    EXPECT_EQ(QuoteLegacyKindNames(unchanged), unchanged);
  }
}

// Random texts of the tokens a config has: quoting adds quotes around
// legacy names that follow their field and a colon, and nothing else; it
// keeps the line count, and it is idempotent.
TEST(LegacyKindNames, ChangesNothingButTheQuotesOnRandomTexts) {
  const std::vector<std::string> tokens = {"type",
                                           "PUSH",
                                           "TARGET",
                                           "LOCOMOTION",
                                           "TERRAIN",
                                           "SWIM",
                                           "kind",
                                           "ROUGH",
                                           ":",
                                           " ",
                                           "  ",
                                           "\n",
                                           "{",
                                           "}",
                                           "\"type: PUSH\"",
                                           "'x'",
                                           "# type: PUSH\n",
                                           "1.5",
                                           "task",
                                           "_",
                                           "typePUSH"};
  Rng rng(20261224);
  for (int round = 0; round < 2000; ++round) {
    std::string text;
    const int length = static_cast<int>(rng.UniformInt(1, 30));
    for (int k = 0; k < length; ++k)
      text +=
          tokens[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(tokens.size()) - 1))];
    const std::string quoted = QuoteLegacyKindNames(text);
    EXPECT_EQ(QuoteLegacyKindNames(quoted), quoted) << text;
    EXPECT_EQ(std::count(quoted.begin(), quoted.end(), '\n'),
              std::count(text.begin(), text.end(), '\n'))
        << text;
    // The text is the quoted one less the quotes it added, and only quotes
    // were added, in pairs.
    size_t added = 0;
    for (size_t i = 0, j = 0; i < quoted.size(); ++i) {
      if (j < text.size() && quoted[i] == text[j]) {
        ++j;
      } else {
        ASSERT_EQ(quoted[i], '"') << "text: " << text << "\nquoted: " << quoted;
        ++added;
      }
      if (i + 1 == quoted.size()) {
        EXPECT_EQ(j, text.size()) << text;
      }
    }
    EXPECT_EQ(added % 2, 0u) << text;
  }
}

// The task block as the writer before string names wrote it for PUSH:
// its name unquoted and every task's settings.
TEST(LegacyKindNames, AnOldTaskBlockReadsAsItsTaskWithItsSettings) {
  const SimConfig c = ParseSimConfig(R"(
task {
  type: PUSH
  push { box_width_modules: 2 box_depth_modules: 1 box_height_modules: 1 box_mass_kg: 1.5
         box_friction: 0.8 gap_modules: 0.5 }
  target { distance_modules: 5 }
  terrain { kind: ROUGH seed: 1 roughness_modules: 0.25 cell_modules: 1 extent_modules: 40
            step_height_modules: 0.25 step_depth_modules: 2 step_count: 10
            step_gap_modules: 0.5 }
})",
                                     "old.pbtxt");
  ASSERT_TRUE(c.task.Holds<PushSpec>()) << c.task.kind();
  EXPECT_EQ(c.task.Get<PushSpec>().box_mass_kg, 1.5);
  const SimConfig t =
      ParseSimConfig("task { type: TARGET target { bearings_deg: [10, 20] } }", "x");
  EXPECT_EQ(t.task.Get<TargetSpec>().bearings_deg, (std::vector<double>{10, 20}));
  EXPECT_EQ(ParseSimConfig("task { type: LOCOMOTION }", "x"), SimConfig{});
  EXPECT_EQ(ParseSimConfig("representation: ARTICULATED", "x"), SimConfig{});
  EXPECT_EQ(ParseSimConfig("representation: RIGID_GROUPS", "x").representation.kind(),
            "RIGID_GROUPS");
}

}  // namespace
}  // namespace molecube
