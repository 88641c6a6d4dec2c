// Simulation config files: the schema's defaults are the struct's, and a
// bad file names the file, the line and the field.
#include "common/config.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/genome_file.h"
#include "common/proto_codec.h"
#include "common/random_creature.h"
#include "common/rng.h"
#include "common/tasks/assemble_spec.h"
#include "common/tasks/push_spec.h"
#include "common/tasks/target_spec.h"
#include "common/text_format.h"

namespace molecube {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseSimConfig(text, "cfg.pbtxt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfig, SchemaDefaultsEqualStructDefaults) {
  EXPECT_EQ(SimConfigFromProto(v1::SimConfig{}), SimConfig{});
  EXPECT_EQ(ParseSimConfig("", "empty"), SimConfig{});
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(SimConfig{})), SimConfig{});
}

TEST(SimConfig, PapersPhases) {
  const SimConfig c;
  EXPECT_EQ(c.RestSteps(), 300);
  EXPECT_EQ(c.MotionSteps(), 900);
  EXPECT_DOUBLE_EQ(MaxTargetVelocity(c.controller.Get<DirectiveSpec>()), 8.0);
}

TEST(SimConfig, FieldsAreRead) {
  const SimConfig c = ParseSimConfig("friction: 0.5\ndirectives { terms_per_directive: 1 }\n", "x");
  EXPECT_EQ(c.friction, 0.5);
  EXPECT_EQ(c.controller.Get<DirectiveSpec>().terms_per_directive, 1);
}

TEST(SimConfig, SyntaxErrorNamesLineAndColumn) {
  const std::string e = ErrorOf("friction: 0.5\nrest_s 5\n");
  EXPECT_NE(e.find("cfg.pbtxt:2:"), std::string::npos) << e;
}

TEST(SimConfig, UnknownFieldIsNamed) {
  const std::string e = ErrorOf("frction: 0.5\n");
  EXPECT_NE(e.find("cfg.pbtxt:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("frction"), std::string::npos) << e;
}

TEST(SimConfig, OutOfRangeValueIsNamed) {
  const std::string e = ErrorOf("friction: 5\n");
  EXPECT_NE(e.find("friction = 5"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("time_step_s: 0").find("time_step_s"), std::string::npos);
  EXPECT_NE(ErrorOf("directives { phase_divisions: 0 }").find("phase_divisions"),
            std::string::npos);
}

TEST(SimConfig, RetiredTauInStepsIsRefusedWithItsReplacement) {
  const std::string e = ErrorOf("directives { tau_steps: 60 }\n");
  EXPECT_NE(e.find("cfg.pbtxt"), std::string::npos) << e;
  EXPECT_NE(e.find("tau_steps is retired"), std::string::npos) << e;
  EXPECT_NE(e.find("tau_s"), std::string::npos) << e;
  EXPECT_EQ(ParseSimConfig("directives { tau_s: 0.5 }", "x").controller.Get<DirectiveSpec>().tau_s,
            0.5);
}

TEST(SimConfig, ConnectorsAreOffByDefaultReadBoundedAndOnlyArticulated) {
  EXPECT_FALSE(SimConfig{}.connectors.enabled);
  // Off, they write nothing: every config made before them keeps its bytes.
  EXPECT_FALSE(SimConfigToProto(SimConfig{}).has_connectors());
  const SimConfig c =
      ParseSimConfig("connectors { enabled: true capture_angle_deg: 5 break_force_n: 12.5 }", "x");
  EXPECT_TRUE(c.connectors.enabled);
  EXPECT_EQ(c.connectors.capture_angle_deg, 5);
  EXPECT_EQ(c.connectors.break_force_n, 12.5);
  EXPECT_EQ(c.connectors.capture_distance_modules, 0.1);
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(c)), c);
  EXPECT_EQ(SimConfigError(c), "");
  for (const char* field : {"capture_distance_modules", "capture_angle_deg",
                            "capture_offset_modules", "break_force_n", "break_torque_nm"}) {
    const std::string text = fmt::format("connectors {{ enabled: true {}: 0 }}", field);
    EXPECT_NE(ErrorOf(text).find(fmt::format("connectors.{} = 0", field)), std::string::npos)
        << ErrorOf(text);
  }
  EXPECT_NE(ErrorOf("connectors { capture_angle_deg: 60 }").find("connectors.capture_angle_deg"),
            std::string::npos);
  const std::string rigid =
      ErrorOf("representation: \"RIGID_GROUPS\" connectors { enabled: true }");
  EXPECT_NE(rigid.find("connectors.enabled needs representation ARTICULATED"), std::string::npos)
      << rigid;
}

TEST(SimConfig, AssembleIsReadBoundedAndNeedsConnectors) {
  const SimConfig c = ParseSimConfig(
      "connectors { enabled: true } task { type: \"ASSEMBLE\" assemble { copies: 3 "
      "gap_modules: 1.5 weld_weight: 20 hold_weight: 5 } }",
      "x");
  const AssembleSpec& a = c.task.Get<AssembleSpec>();
  EXPECT_EQ(a.copies, 3);
  EXPECT_EQ(a.gap_modules, 1.5);
  EXPECT_EQ(a.weld_weight, 20);
  EXPECT_EQ(a.hold_weight, 5);
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(c)), c);
  EXPECT_EQ(SimConfigError(c), "");
  const AssembleSpec defaults =
      ParseSimConfig("connectors { enabled: true } task { type: \"ASSEMBLE\" }", "x")
          .task.Get<AssembleSpec>();
  EXPECT_EQ(defaults, AssembleSpec{});
  EXPECT_EQ(defaults.copies, 2);
  // Without connectors nothing could weld: refused, saying what to set.
  const std::string off = ErrorOf("task { type: \"ASSEMBLE\" }");
  EXPECT_NE(off.find("needs connectors"), std::string::npos) << off;
  EXPECT_NE(off.find("connectors { enabled: true }"), std::string::npos) << off;
  for (const auto& [field, bad] : {std::pair{"copies", "0"},
                                   {"copies", "9"},
                                   {"gap_modules", "-1"},
                                   {"weld_weight", "0.5"},
                                   {"hold_weight", "-1"}}) {
    const std::string text = fmt::format(
        "connectors {{ enabled: true }} task {{ type: \"ASSEMBLE\" assemble {{ {}: {} }} }}", field,
        bad);
    EXPECT_NE(ErrorOf(text).find(fmt::format("task.assemble.{} = {}", field, bad)),
              std::string::npos)
        << ErrorOf(text);
  }
}

// The text of a config of ASSEMBLE with connectors, these copies and these
// partners.
std::string AssembleWithPartners(int copies, const std::vector<Genome>& partners) {
  std::string text = fmt::format(
      "connectors {{ enabled: true }} task {{ type: \"ASSEMBLE\" assemble {{ copies: {} }} }}\n",
      copies);
  for (const Genome& partner : partners)
    text += "partners {\n" + GenomeToText(partner) + "}\n";
  return text;
}

// Random creatures with latch genes, valid under the default limits.
RandomCreatureOptions LatchingCreatures() {
  SimConfig latching;
  latching.connectors.enabled = true;
  RandomCreatureOptions options;
  options.limits = latching.Limits();
  return options;
}

TEST(SimConfig, PartnersRoundTripThroughTheFormatsAndStandBesideTheCopies) {
  const RandomCreatureOptions options = LatchingCreatures();
  Rng rng(17);
  for (int i = 0; i < 40; ++i) {
    const int copies = 1 + i % 3;
    std::vector<Genome> partners;
    const int count = 1 + static_cast<int>(rng.UniformInt(0, 8 - copies - 1));
    for (int k = 0; k < count; ++k)
      partners.push_back(RandomCreature(options, rng));
    const SimConfig c = ParseSimConfig(AssembleWithPartners(copies, partners), "x");
    ASSERT_EQ(SimConfigError(c), "") << "config " << i;
    EXPECT_EQ(c.partners, partners) << "config " << i;
    EXPECT_EQ(SimConfigFromProto(SimConfigToProto(c)), c) << "config " << i;
  }
  // None: nothing written, so a config's bytes (and hash) are what they were.
  EXPECT_EQ(SimConfigToProto(SimConfig{}).partners_size(), 0);
}

TEST(SimConfig, BadPartnersAreRefusedNamingWhichAndWhy) {
  const RandomCreatureOptions options = LatchingCreatures();
  Rng rng(3);
  const Genome partner = RandomCreature(4, options, rng);
  // One copy and one partner make two creatures; alone, one copy is refused.
  EXPECT_EQ(ErrorOf(AssembleWithPartners(1, {partner})), "");
  const std::string alone = ErrorOf(AssembleWithPartners(1, {}));
  EXPECT_NE(alone.find("task.assemble.copies = 1 and 0 partners make a scene of 1 creatures"),
            std::string::npos)
      << alone;
  const std::string crowd = ErrorOf(AssembleWithPartners(2, std::vector<Genome>(7, partner)));
  EXPECT_NE(crowd.find("scene of 9 creatures, outside [2, 8]"), std::string::npos) << crowd;
  // A task that stands one creature has no place for them.
  const std::string one =
      ErrorOf("connectors { enabled: true } partners {\n" + GenomeToText(partner) + "}\n");
  EXPECT_NE(one.find("partners: 1 genomes are given, but task.type = \"LOCOMOTION\" stands one "
                     "creature"),
            std::string::npos)
      << one;
  EXPECT_NE(one.find("ASSEMBLE"), std::string::npos) << one;
  // A partner bigger than the config allows, or without the latch genes
  // that connectors need, is named by its place.
  const std::string too_big = ErrorOf(
      "max_modules: 3 " + AssembleWithPartners(1, {RandomCreature(2, options, rng), partner}));
  EXPECT_NE(too_big.find("cfg.pbtxt: partners[1]: "), std::string::npos) << too_big;
  const std::string no_latches =
      ErrorOf("task { type: \"ASSEMBLE\" } connectors { enabled: true } partners {\n" +
              GenomeToText(RandomCreature(3, RandomCreatureOptions{}, rng)) + "}\n");
  EXPECT_NE(no_latches.find("partners[0]: "), std::string::npos) << no_latches;
  // A body that does not decode is named with the decoder's reason.
  const std::string broken = ErrorOf(
      "connectors { enabled: true } task { type: \"ASSEMBLE\" assemble { copies: 1 } } "
      "partners { body: 4294967295 }");
  EXPECT_NE(broken.find("cfg.pbtxt: partners[0]: "), std::string::npos) << broken;
}

TEST(SimConfig, StagesAreReadRoundTripAndBadOnesAreNamed) {
  const SimConfig c = ParseSimConfig(
      "task { type: \"PUSH\" push { stages { kind: \"REACH_BOX\" weight: 2 goal_modules: 1.5 } "
      "stages { kind: \"PUSH_BOX\" } } }",
      "x");
  const std::vector<StageSpec>& stages = c.task.Get<PushSpec>().stages;
  ASSERT_EQ(stages.size(), 2U);
  EXPECT_EQ(stages[0], (StageSpec{"REACH_BOX", 2.0, 1.5}));
  EXPECT_EQ(stages[1], (StageSpec{"PUSH_BOX", 1.0, 1.0}));
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(c)), c);
  // None by default, and then nothing is written.
  EXPECT_TRUE(ParseSimConfig("task { type: \"PUSH\" }", "x").task.Get<PushSpec>().stages.empty());
  EXPECT_EQ(
      SimConfigToProto(ParseSimConfig("task { type: \"PUSH\" }", "x")).task().push().stages_size(),
      0);
  const std::string fly = ErrorOf("task { type: \"PUSH\" push { stages { kind: \"FLY\" } } }");
  EXPECT_NE(fly.find("task.push.stages[0].kind = \"FLY\" is not a stage of PUSH (REACH_BOX, "
                     "PUSH_BOX)"),
            std::string::npos)
      << fly;
  const std::string other =
      ErrorOf("task { type: \"TARGET\" target { stages { kind: \"REACH_BOX\" } } }");
  EXPECT_NE(other.find("task.target.stages[0].kind = \"REACH_BOX\" is not a stage of TARGET "
                       "(REACH_TARGET)"),
            std::string::npos)
      << other;
  const std::string weight = ErrorOf(
      "task { type: \"PUSH\" push { stages { kind: \"REACH_BOX\" } stages { kind: \"PUSH_BOX\" "
      "weight: 0 } } }");
  EXPECT_NE(weight.find("task.push.stages[1].weight = 0 is outside (0, 1000]"), std::string::npos)
      << weight;
  const std::string goal = ErrorOf(
      "task { type: \"TARGET\" target { stages { kind: \"REACH_TARGET\" goal_modules: -1 } } }");
  EXPECT_NE(goal.find("task.target.stages[0].goal_modules = -1 is outside (0, 1000]"),
            std::string::npos)
      << goal;
}

TEST(SimConfig, ControlAndMotorSettingsAreReadAndBounded) {
  const SimConfig c = ParseSimConfig(
      "control { rate_hz: 30 } motor { model: DC_SERVO no_load_speed_rad_s: 2 }", "x");
  EXPECT_EQ(c.control.rate_hz, 30);
  EXPECT_EQ(c.motor.model, MotorModel::kDcServo);
  EXPECT_EQ(c.motor.no_load_speed_rad_s, 2);
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(c)), c);
  EXPECT_NE(ErrorOf("control { rate_hz: 2000 }").find("control.rate_hz = 2000"), std::string::npos);
  EXPECT_NE(ErrorOf("motor { no_load_speed_rad_s: 0 }").find("motor.no_load_speed_rad_s = 0"),
            std::string::npos);
  const SimConfig loop = ParseSimConfig("motor { position_gain_per_s: 10 max_lag_rad: 0.25 }", "x");
  EXPECT_EQ(loop.motor.position_gain_per_s, 10);
  EXPECT_EQ(loop.motor.max_lag_rad, 0.25);
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(loop)), loop);
  EXPECT_NE(ErrorOf("motor { position_gain_per_s: -1 }").find("motor.position_gain_per_s = -1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("motor { max_lag_rad: 0 }").find("motor.max_lag_rad = 0"), std::string::npos);
  // A motor block from before the loop keeps its bytes.
  EXPECT_FALSE(SimConfigToProto(ParseSimConfig("motor { model: DC_SERVO }", "x"))
                   .motor()
                   .has_position_gain_per_s());
  EXPECT_NE(ErrorOf("control { rate_hz: 50 }").find("does not divide the control period"),
            std::string::npos);
  EXPECT_NE(ErrorOf("representation: MULTIBODY").find("MULTIBODY is retired"), std::string::npos);
  // The defaults write nothing: configs made before these settings keep their bytes.
  EXPECT_FALSE(SimConfigToProto(SimConfig{}).has_control());
  EXPECT_FALSE(SimConfigToProto(SimConfig{}).has_motor());
  EXPECT_FALSE(SimConfigToProto(SimConfig{}).has_solver());
  const SimConfig sub = ParseSimConfig("solver { substeps: 4 }", "x");
  EXPECT_EQ(sub.solver.substeps, 4);
  EXPECT_EQ(sub.PhysicsStepS(), sub.time_step_s / 4);
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(sub)), sub);
}

TEST(SimConfig, GroundTiltIsReadAndBounded) {
  const SimConfig c = ParseSimConfig("ground_tilt_deg: 2 ground_tilt_azimuth_deg: 30", "x");
  EXPECT_EQ(c.ground_tilt_deg, 2);
  EXPECT_EQ(c.ground_tilt_azimuth_deg, 30);
  EXPECT_NE(ErrorOf("ground_tilt_deg: 46").find("ground_tilt_deg = 46"), std::string::npos);
}

TEST(SimConfig, BadTrialSettingsAreRefusedWithTheFieldNamed) {
  EXPECT_EQ(ErrorOf("trials { count: 4 friction_range: 0.05 }"), "");
  for (const auto& [text, named] : std::vector<std::pair<std::string, std::string>>{
           {"trials { count: 0 }", "trials.count = 0"},
           {"trials { count: 65 friction_range: 0.1 }", "trials.count = 65"},
           {"trials { count: 2 friction_range: 0.7 }", "trials.friction_range = 0.7"},
           {"trials { count: 2 torque_range: -0.1 }", "trials.torque_range = -0.1"},
           {"trials { count: 2 mass_range: nan }", "trials.mass_range = nan"},
           {"trials { count: 2 tilt_deg: 11 }", "trials.tilt_deg = 11"},
           {"trials { count: 2 rest_angle_deg: 30 }", "trials.rest_angle_deg = 30"},
           {"trials { count: 2 tilt_deg: 1 aggregate: QUANTILE quantile: 1.5 }",
            "trials.quantile = 1.5"},
           {"trials { count: 3 }", "trials.count = 3 but no perturbation range is set"},
       }) {
    const std::string error = ErrorOf(text);
    EXPECT_NE(error.find("cfg.pbtxt"), std::string::npos) << text << " -> " << error;
    EXPECT_NE(error.find(named), std::string::npos) << text << " -> " << error;
  }
  EXPECT_NE(ErrorOf("trials { aggregate: MEDIAN }").find("MEDIAN"), std::string::npos);
}

TEST(SimConfig, MissingFileIsNamed) {
  try {
    LoadSimConfigFile("/nonexistent/sim.pbtxt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/sim.pbtxt"), std::string::npos);
  }
}

}  // namespace
}  // namespace molecube
