// The controller seam, gene side, for each of SINE, NEURAL and CPG, over
// many random creatures with a fixed seed: random genes are valid and in
// range, every format (protobuf, text, JSON) gives back the same genome, a
// genome is refused under another controller, and the schema carries each
// controller's settings. SINE's wire form and hash are those of every run
// before the other controllers (the golden tests hold the figures).
#include "common/controller.h"

#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/config.h"
#include "common/controllers/cpg_genes.h"
#include "common/controllers/neural_genes.h"
#include "common/genome_file.h"
#include "common/hash.h"
#include "common/input_error.h"
#include "common/proto_codec.h"
#include "common/random_creature.h"
#include "common/validity.h"
#include "molecube/v1/genome.pb.h"
#include "tests/worker/kind_files.h"

namespace molecube {
namespace {

const std::vector<std::string> kAll = {"SINE", "NEURAL", "CPG"};

ControllerChoice SpecOf(const std::string& name) {
  return ControllerOfName(name);
}

RandomCreatureOptions OptionsOf(const std::string& name) {
  return {{1, 20, 4}, SpecOf(name), 0.2};
}

class EachController : public testing::TestWithParam<std::string> {};

TEST_P(EachController, RandomGenesAreValidAndInRange) {
  const ControllerChoice spec = SpecOf(GetParam());
  const ControllerGenes& genes = GenesOf(spec);
  Rng rng(101);
  for (int i = 0; i < 500; ++i) {
    const Genome g = RandomCreature(OptionsOf(GetParam()), rng);
    ASSERT_EQ(g.controller, GetParam());
    ASSERT_TRUE(CheckGenome(g, {1, 20, 4}, spec).ok());
    for (const Module& m : g.modules) {
      if (m.type == ModuleType::kPassive) {
        ASSERT_TRUE(m.gene.empty());
        continue;
      }
      ASSERT_EQ(m.gene.size(), genes.GeneSize(spec));
      for (int v = 0; v < m.gene.size(); ++v) {
        ASSERT_GE(m.gene[v], genes.Range(v, spec).low);
        ASSERT_LE(m.gene[v], genes.Range(v, spec).high);
      }
    }
  }
}

TEST_P(EachController, EveryFormatGivesBackTheSameGenome) {
  Rng rng(102);
  for (int i = 0; i < 200; ++i) {
    const Genome g = RandomCreature(OptionsOf(GetParam()), rng);
    Genome from_proto;
    ASSERT_TRUE(GenomeFromProto(GenomeToProto(g), 30, &from_proto).ok());
    ASSERT_EQ(from_proto, g);
    ASSERT_EQ(ParseGenomeText(GenomeToText(g), "g.pbtxt", 30), g);
    ASSERT_EQ(ParseGenomeJson(GenomeToJson(g).dump(), "g.json", 30), g);
    ASSERT_EQ(GenomeHash(from_proto), GenomeHash(g));
  }
}

// With connectors, a molecube's gene goes on with its controller's latch
// values: random ones are valid and in range, a genome without them is
// refused, and every format carries them.
TEST(LatchGenes, RandomGenesWithLatchValuesAreValidAndEveryFormatCarriesThem) {
  int with_latches = 0;
  for (const std::string& name : kAll) {
    const ControllerChoice spec = SpecOf(name);
    if (GenesOf(spec).LatchGeneSize(spec) == 0)
      continue;
    ++with_latches;
    const BodyLimits limits{1, 20, 4, /*latch_genes=*/true};
    const GeneShape shape(spec, true);
    EXPECT_EQ(shape.Size(), GenesOf(spec).GeneSize(spec) + GenesOf(spec).LatchGeneSize(spec));
    Rng rng(104);
    for (int i = 0; i < 200; ++i) {
      const Genome g = RandomCreature({limits, spec, 0.2}, rng);
      ASSERT_TRUE(CheckGenome(g, limits, spec).ok())
          << name << ": " << CheckGenome(g, limits, spec).Message();
      // Without latch values the same genome is refused: they are part of it.
      EXPECT_FALSE(CheckGenome(g, {1, 20, 4}, spec).ok());
      Genome from_proto;
      ASSERT_TRUE(GenomeFromProto(GenomeToProto(g), 30, &from_proto).ok());
      ASSERT_EQ(from_proto, g) << name;
      ASSERT_EQ(ParseGenomeText(GenomeToText(g), "g.pbtxt", 30), g) << name;
      ASSERT_EQ(ParseGenomeJson(GenomeToJson(g).dump(), "g.json", 30), g) << name;
      ASSERT_EQ(GenomeHash(from_proto), GenomeHash(g));
    }
    // A latch value out of range names itself.
    Genome g = RandomCreature({limits, spec, 0.0}, rng);
    g.modules[0].gene.set(shape.Size() - 1, shape.Range(shape.Size() - 1).high + 1);
    const Validity v = CheckGenome(g, limits, spec);
    EXPECT_NE(v.Message().find("latch "), std::string::npos) << v.Message();
  }
  EXPECT_EQ(with_latches, 3);  // SINE, NEURAL and CPG all drive latches
}

TEST_P(EachController, AGenomeIsRefusedUnderAnotherController) {
  Rng rng(103);
  const Genome g = RandomCreature(OptionsOf(GetParam()), rng);
  for (const std::string& other : kAll) {
    if (other == GetParam())
      continue;
    const Validity v = CheckGenome(g, {1, 20, 4}, SpecOf(other));
    EXPECT_EQ(v.reason, InvalidReason::kControllerMismatch) << v.Message();
    EXPECT_NE(v.detail.find(GetParam()), std::string::npos) << v.detail;
  }
}

TEST_P(EachController, AValueOutOfRangeIsRefusedWithItsName) {
  const ControllerChoice spec = SpecOf(GetParam());
  const ControllerGenes& genes = GenesOf(spec);
  Genome g{{Module{}}, GetParam()};
  Rng rng(104);
  g.modules[0].gene = genes.Random(spec, rng);
  for (int v = 0; v < g.modules[0].gene.size(); ++v) {
    Genome bad = g;
    bad.modules[0].gene.set(v, genes.Range(v, spec).high + 1);
    const Validity validity = CheckGenome(bad, {1, 20, 4}, spec);
    ASSERT_EQ(validity.reason, InvalidReason::kDirectiveOutOfRange) << v;
    ASSERT_NE(validity.detail.find(genes.ValueName(v, spec)), std::string::npos) << validity.detail;
  }
  Genome short_gene = g;
  short_gene.modules[0].gene = Gene{1};
  EXPECT_EQ(CheckGenome(short_gene, {1, 20, 4}, spec).reason, InvalidReason::kWrongTermCount);
}

INSTANTIATE_TEST_SUITE_P(Controllers, EachController, testing::ValuesIn(kAll),
                         [](const auto& test) {
                           return test.param;
                         });

// Every kind under common/controllers/ registered, with the hash id it had
// as the schema's enum value: the static link kept them all.
TEST(Controller, EveryBuiltInControllerIsRegisteredWithItsHashId) {
  EXPECT_EQ(ControllerKindNames(), KindsOfSettingsFiles("common/controllers", "_genes.cc"));
  EXPECT_EQ(FindControllerKind("SINE")->hash_id, 0);
  EXPECT_EQ(FindControllerKind("NEURAL")->hash_id, 1);
  EXPECT_EQ(FindControllerKind("CPG")->hash_id, 2);
  EXPECT_EQ(FindControllerKind("EXTERNAL")->hash_id, 4);
  for (const std::string& name : ControllerKindNames())
    EXPECT_EQ(FindControllerKindById(FindControllerKind(name)->hash_id)->name, name);
  EXPECT_EQ(FindControllerKind("sine"), nullptr);
  EXPECT_EQ(ControllerOfName("FUZZY").kind(), "FUZZY");
  EXPECT_NE(ControllerSpecError(ControllerOfName("FUZZY")).find("CPG, EXTERNAL, NEURAL, SINE"),
            std::string::npos);
}

// Run stores from before the names hold the closed enum's number (field 3):
// they decode to the same genome, with the same hash.
TEST(Controller, AStoredGenomeFromBeforeTheNamesDecodes) {
  Rng rng(108);
  for (const std::string& name : {std::string("NEURAL"), std::string("CPG")}) {
    for (int i = 0; i < 50; ++i) {
      const Genome g = RandomCreature(OptionsOf(name), rng);
      v1::Genome old = GenomeToProto(g);
      old.clear_controller();
      old.set_legacy_controller(FindControllerKind(name)->hash_id);
      Genome back;
      ASSERT_TRUE(GenomeFromProto(old, 30, &back).ok());
      ASSERT_EQ(back, g);
      ASSERT_EQ(GenomeHash(back), GenomeHash(g));
    }
  }
  v1::Genome unknown;
  unknown.add_body(0);
  unknown.set_legacy_controller(77);
  Genome out;
  const Validity v = GenomeFromProto(unknown, 30, &out);
  EXPECT_EQ(v.reason, InvalidReason::kControllerMismatch);
  EXPECT_NE(v.detail.find("77"), std::string::npos) << v.detail;
  // Text files spelled the enum's identifiers unquoted.
  const Genome g = RandomCreature(OptionsOf("CPG"), rng);
  std::string text = GenomeToText(g);
  const size_t at = text.find("\"CPG\"");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 5, "CPG");
  EXPECT_EQ(ParseGenomeText(text, "old.pbtxt", 30), g);
}

TEST(Controller, ASineGenomeKeepsItsDirectivesOnTheWire) {
  Rng rng(105);
  const Genome g = RandomCreature(OptionsOf("SINE"), rng);
  const v1::Genome proto = GenomeToProto(g);
  EXPECT_FALSE(proto.has_controller());
  EXPECT_EQ(proto.genes_size(), 0);
  EXPECT_EQ(proto.directives_size(), static_cast<int>(g.modules.size()));
  EXPECT_FALSE(GenomeToJson(g).contains("controller"));
  EXPECT_TRUE(GenomeToJson(g).contains("directives"));
}

TEST(Controller, TheSameBodyHashesApartUnderEachController) {
  Genome g{{Module{}}};
  std::set<uint64_t> hashes;
  for (const std::string& name : kAll) {
    g.controller = name;
    g.modules[0].gene = Gene{1, 2, 3, 4, 5, 6};
    hashes.insert(GenomeHash(g));
  }
  EXPECT_EQ(hashes.size(), 3u);
}

TEST(Controller, MixedOrMiscountedWireFormsAreRefused) {
  Rng rng(106);
  const Genome neural = RandomCreature(OptionsOf("NEURAL"), rng);
  Genome out;

  v1::Genome with_directives = GenomeToProto(neural);
  with_directives.add_directives();
  Validity v = GenomeFromProto(with_directives, 30, &out);
  EXPECT_EQ(v.reason, InvalidReason::kDirectiveCountMismatch) << v.Message();
  EXPECT_TRUE(out.modules.empty());

  v1::Genome one_gene_short = GenomeToProto(neural);
  one_gene_short.mutable_genes()->RemoveLast();
  EXPECT_EQ(GenomeFromProto(one_gene_short, 30, &out).reason,
            InvalidReason::kDirectiveCountMismatch);

  v1::Genome wide = GenomeToProto(neural);
  wide.mutable_genes(0)->set_values(0, 40000);  // past 16 bits
  v = GenomeFromProto(wide, 30, &out);
  EXPECT_EQ(v.reason, InvalidReason::kDirectiveOutOfRange) << v.Message();
  EXPECT_NE(v.detail.find("40000"), std::string::npos) << v.detail;

  const std::string json = R"({"controller": "FUZZY", "body": "0000", "genes": [[]]})";
  try {
    ParseGenomeJson(json, "g.json", 30);
    ADD_FAILURE() << "an unknown controller name was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("FUZZY"), std::string::npos) << e.what();
  }
}

TEST(Controller, TheSimConfigCarriesTheControllerAndItsSettings) {
  const SimConfig neural = ParseSimConfig(
      "controller: NEURAL\nneural { weight_step: 0.25 clock_period_s: 0 }\n", "n.pbtxt");
  EXPECT_EQ(neural.controller.kind(), "NEURAL");
  EXPECT_EQ(neural.controller.Get<NeuralSpec>().weight_step, 0.25);
  EXPECT_EQ(neural.controller.Get<NeuralSpec>().clock_period_s, 0.0);
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(neural)), neural);

  const SimConfig cpg =
      ParseSimConfig("controller: CPG\ncpg { max_feedback_steps: 0 lag_divisions: 8 }\n", "c");
  EXPECT_EQ(cpg.controller.kind(), "CPG");
  EXPECT_EQ(SimConfigFromProto(SimConfigToProto(cpg)), cpg);
  EXPECT_EQ(cpg.controller.Get<CpgSpec>().lag_divisions, 8);
  EXPECT_EQ(ParseSimConfig("controller: \"CPG\"\n", "c"), ParseSimConfig("controller: CPG\n", "c"));

  // Only the chosen controller's settings are written.
  const v1::SimConfig neural_proto = SimConfigToProto(neural);
  EXPECT_EQ(neural_proto.controller(), "NEURAL");
  EXPECT_TRUE(neural_proto.has_neural());
  EXPECT_FALSE(neural_proto.has_cpg());
  EXPECT_FALSE(neural_proto.has_directives());

  // SINE writes its directives and no name: its config bytes are unchanged.
  const v1::SimConfig sine = SimConfigToProto(SimConfig{});
  EXPECT_FALSE(sine.has_controller());
  EXPECT_TRUE(sine.has_directives());
  EXPECT_FALSE(sine.has_neural());
  EXPECT_FALSE(sine.has_cpg());
}

TEST(Controller, BadControllerSettingsAreRefusedWithTheFieldNamed) {
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {"controller: NEURAL\nneural { weight_step: 0 }", "neural.weight_step"},
           {"controller: NEURAL\nneural { max_velocity_rad_s: -1 }", "neural.max_velocity_rad_s"},
           {"controller: NEURAL\nneural { clock_period_s: -2 }", "neural.clock_period_s"},
           {"controller: CPG\ncpg { lag_divisions: 0 }", "cpg.lag_divisions"},
           {"controller: CPG\ncpg { coupling_step: 0 }", "cpg.coupling_step"},
           {"directives { phase_divisions: 40000 }", "directives.phase_divisions"},
           {"controller: \"FUZZY\"", "controller = \"FUZZY\""},
       }) {
    try {
      ParseSimConfig(text, "bad.pbtxt");
      ADD_FAILURE() << text << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(Controller, NeuralWeightsAreDrawnNearZeroMoreOften) {
  const ControllerChoice spec = SpecOf("NEURAL");
  Rng rng(107);
  int small = 0, large = 0, total = 0;
  const int m = spec.Get<NeuralSpec>().max_weight_steps;
  for (int i = 0; i < 2000; ++i) {
    for (int w : GenesOf(spec).Random(spec, rng)) {
      small += std::abs(w) <= m / 4 ? 1 : 0;
      large += std::abs(w) > 3 * m / 4 ? 1 : 0;
      ++total;
    }
  }
  // The mean of two uniform draws, truncated towards 0: the exact odds,
  // counted over every pair (about 7/16 and 1/16 of a continuous triangle).
  int64_t pairs = 0, small_pairs = 0, large_pairs = 0;
  for (int a = -m; a <= m; ++a) {
    for (int b = -m; b <= m; ++b) {
      const int w = (a + b) / 2;
      small_pairs += std::abs(w) <= m / 4 ? 1 : 0;
      large_pairs += std::abs(w) > 3 * m / 4 ? 1 : 0;
      ++pairs;
    }
  }
  EXPECT_NEAR(static_cast<double>(small) / total, static_cast<double>(small_pairs) / pairs, 0.01);
  EXPECT_NEAR(static_cast<double>(large) / total, static_cast<double>(large_pairs) / pairs, 0.01);
  EXPECT_GT(small, 4 * large);
}

}  // namespace
}  // namespace molecube
