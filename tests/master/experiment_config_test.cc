// Experiment config files: the schema's defaults are the paper's, the
// shipped experiments load, and every refused case says why.
#include <filesystem>

#include <gtest/gtest.h>

#include "common/text_format.h"
#include "master/evolution/experiment_config_codec.h"
#include "master/evolution/search.h"

namespace molecube {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseExperimentConfig(text, "exp.pbtxt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

TEST(ExperimentConfig, RetiredTauInStepsIsRefused) {
  EXPECT_CONTAINS(ErrorOf("sim { directives { tau_steps: 60 } }"),
                  "exp.pbtxt: sim.directives.tau_steps is retired");
}

TEST(ExperimentConfig, DefaultsAreThePapers) {
  const ExperimentConfig c = ParseExperimentConfig("", "empty");
  EXPECT_EQ(c, ExperimentConfig{});
  EXPECT_EQ(c.population_size, 1024);
  EXPECT_EQ(c.KeptCount(), 256);
  EXPECT_EQ(c.min_modules, 8);
  EXPECT_EQ(c.max_modules, 30);
  EXPECT_EQ(c.rate(OperatorKind::kBranchSwap), 0.25);
  EXPECT_EQ(c.rate(OperatorKind::kAddBranch), 0.05);
  EXPECT_EQ(c.rate(OperatorKind::kChangeMove), 0.15);
  EXPECT_EQ(c.rate(OperatorKind::kSmoothChangeMove), 0.10);
  EXPECT_EQ(c.rate(OperatorKind::kRemoveBranch), 0.0);
  EXPECT_EQ(c.parent_selection, ParentSelection::kUniform);
  EXPECT_EQ(c.sim.rest_s, 5.0);
  EXPECT_EQ(c.sim.motion_s, 15.0);
  EXPECT_EQ(c.sim.controller.Get<DirectiveSpec>().terms_per_directive, 2);
  EXPECT_EQ(ExperimentConfigError(c), "");
}

TEST(ExperimentConfig, ProtoRoundTrip) {
  ExperimentConfig c;
  c.seed = 77;
  c.stop.target_fitness = 12.5;
  c.rates[static_cast<size_t>(OperatorKind::kMoveBranch)] = 0.0;
  c.rates[static_cast<size_t>(OperatorKind::kRemoveBranch)] = 0.05;
  c.parent_selection = ParentSelection::kTournament;
  c.sim.friction = 0.6;
  EXPECT_EQ(ExperimentConfigFromProto(ExperimentConfigToProto(c)), c);
}

TEST(ExperimentConfig, EveryOperatorHasARateField) {
  for (int i = 0; i < kOperatorCount; ++i) {
    EXPECT_NE(
        v1::OperatorRates::descriptor()->FindFieldByName(std::string(OperatorName(OperatorAt(i)))),
        nullptr)
        << OperatorName(OperatorAt(i));
    EXPECT_EQ(OperatorFromName(OperatorName(OperatorAt(i))), OperatorAt(i));
  }
}

TEST(ExperimentConfig, ShippedExperimentsLoad) {
  const ExperimentConfig paper =
      LoadExperimentConfigFile(MOLECUBE_SOURCE_DIR "/experiments/paper.pbtxt");
  ExperimentConfig expected;
  expected.name = "paper";
  EXPECT_EQ(paper, expected) << "paper.pbtxt must spell out exactly the paper's defaults";
  const ExperimentConfig quick =
      LoadExperimentConfigFile(MOLECUBE_SOURCE_DIR "/experiments/quick.pbtxt");
  EXPECT_LT(quick.population_size, paper.population_size);
  EXPECT_EQ(quick.rates, paper.rates);
  // The demo evolves with robust fitness; the paper judged by one trial.
  EXPECT_GT(quick.sim.trials.count, 1);
  EXPECT_TRUE(quick.sim.trials.Perturbs());
  EXPECT_EQ(paper.sim.trials.count, 1);
  // Every other shipped experiment loads too, its task's settings checked.
  int loaded = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(MOLECUBE_SOURCE_DIR "/experiments")) {
    if (entry.path().extension() != ".pbtxt")
      continue;
    EXPECT_NO_THROW(LoadExperimentConfigFile(entry.path().string())) << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 12);
}

TEST(ExperimentConfig, SyntaxErrorNamesLineAndField) {
  const std::string e = ErrorOf("seed: 3\npopulaton_size: 10\n");
  EXPECT_CONTAINS(e, "exp.pbtxt:2:");
  EXPECT_CONTAINS(e, "populaton_size");
  EXPECT_CONTAINS(ErrorOf("rates { branch_swap: \"x\" }"), "exp.pbtxt:1:");
}

TEST(ExperimentConfig, RatesThatDoNotAddUpAreRefused) {
  const std::string e = ErrorOf("rates { branch_swap: 0.20 }");
  EXPECT_CONTAINS(e, "exp.pbtxt: ");
  EXPECT_CONTAINS(e, "add up to 0.95, not 1");
  EXPECT_CONTAINS(ErrorOf("kept_fraction: 0.5"), "add up to 1.25, not 1");
  EXPECT_CONTAINS(ErrorOf("rates { add_leaf: -0.05 remove_leaf: 0.15 }"),
                  "rates.add_leaf = -0.05 is outside [0, 1]");
}

TEST(ExperimentConfig, KeptFractionOutsideZeroOneIsRefused) {
  for (const char* text :
       {"kept_fraction: 0", "kept_fraction: 1", "kept_fraction: 1.5", "kept_fraction: -0.25"}) {
    EXPECT_CONTAINS(ErrorOf(text), "is outside (0, 1)");
  }
  // A fraction in (0, 1) that still keeps nobody.
  EXPECT_CONTAINS(ErrorOf("population_size: 3 kept_fraction: 0.1 rates { branch_swap: 0.4 }"),
                  "keeps 0 creatures");
}

TEST(ExperimentConfig, ModuleLimitsAreChecked) {
  EXPECT_CONTAINS(ErrorOf("min_modules: 12 max_modules: 10"),
                  "min_modules = 12 is greater than max_modules = 10");
  EXPECT_CONTAINS(ErrorOf("max_modules: 40"),
                  "max_modules = 40 is greater than sim.max_modules = 30");
  EXPECT_CONTAINS(ErrorOf("min_modules: 0"), "min_modules = 0 is below 1");
  EXPECT_CONTAINS(ErrorOf("min_modules: 1 max_modules: 5 sim { max_connections: 1 }"),
                  "needs sim.max_connections >= 2");
}

TEST(ExperimentConfig, OtherRangesAreNamed) {
  EXPECT_CONTAINS(ErrorOf("population_size: 1"), "population_size = 1 is outside [2, 100000]");
  EXPECT_CONTAINS(ErrorOf("parent_selection: TOURNAMENT tournament_size: 300"),
                  "tournament_size = 300 is outside [1, 256]");
  EXPECT_CONTAINS(ErrorOf("stop { generations: 0 }"), "stop.generations = 0");
  EXPECT_CONTAINS(ErrorOf("stop { target_fitness: nan }"), "stop.target_fitness");
  EXPECT_CONTAINS(ErrorOf("passive_fraction: 2"), "passive_fraction = 2");
  EXPECT_CONTAINS(ErrorOf("sim { friction: 7 }"), "sim.friction = 7");
}

TEST(ExperimentConfig, MapElitesSettingsAreCheckedAndRoundTrip) {
  const ExperimentConfig qd =
      LoadExperimentConfigFile(MOLECUBE_SOURCE_DIR "/experiments/qd-quick.pbtxt");
  EXPECT_EQ(qd.algorithm.kind(), "MAP_ELITES");
  const MapElitesConfig& grid = qd.algorithm.Get<MapElitesConfig>();
  ASSERT_EQ(grid.axes.size(), 2u);
  EXPECT_EQ(grid.axes[0].descriptor, Descriptor::kModuleCount);
  EXPECT_EQ(grid.axes[1].descriptor, Descriptor::kLongestLimb);
  EXPECT_EQ(ExperimentConfigFromProto(ExperimentConfigToProto(qd)), qd);
  const std::string me = "algorithm: MAP_ELITES\n";
  EXPECT_CONTAINS(ErrorOf(me), "map_elites has 0 axes; MAP_ELITES needs 1 to 3");
  EXPECT_CONTAINS(ErrorOf(me + "map_elites { axes { name: \"reach\" } }"),
                  "map_elites.axes[0].name = 'reach' is not a descriptor");
  EXPECT_CONTAINS(ErrorOf(me + "map_elites { axes { name: \"symmetry\" bins: 0 } }"),
                  "map_elites.axes[0].bins = 0 is outside [1, 1000]");
  EXPECT_CONTAINS(ErrorOf(me + "map_elites { axes { name: \"symmetry\" min: 1 max: 1 } }"),
                  "map_elites.axes[0] (symmetry): min = 1 must be below max = 1");
  EXPECT_CONTAINS(ErrorOf("map_elites { axes { name: \"symmetry\" } }"),
                  "map_elites is set but algorithm is GENERATIONAL: set algorithm: \"MAP_ELITES\"");
  // The unquoted names of the closed enum still read; an unknown name is
  // refused, naming the field and the known ones.
  EXPECT_EQ(ParseExperimentConfig("algorithm: GENERATIONAL", "x").algorithm, DefaultAlgorithm());
  EXPECT_CONTAINS(ErrorOf("algorithm: \"CMA_ES\""),
                  "algorithm = \"CMA_ES\" is not a registered search algorithm (GENERATIONAL, ");
}

// Every kind under master/evolution/algorithms/ registered: the static link
// kept them all.
TEST(ExperimentConfig, EveryBuiltInAlgorithmIsRegistered) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(MOLECUBE_SOURCE_DIR) +
                                                               "/master/evolution/algorithms"))
    files.push_back(entry.path().stem().string());
  EXPECT_EQ(AlgorithmKindNames().size(), files.size());
  for (const std::string& name : AlgorithmKindNames())
    EXPECT_NE(FindAlgorithmKind(name)->algorithm, nullptr) << name;
  EXPECT_NE(FindAlgorithmKind("GENERATIONAL"), nullptr);
  EXPECT_NE(FindAlgorithmKind("MAP_ELITES"), nullptr);
}

}  // namespace
}  // namespace molecube
