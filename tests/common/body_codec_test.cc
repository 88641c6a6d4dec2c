// The 16-bit word codec, the packed hex form and the protobuf and JSON
// codecs: round trips on thousands of random creatures, and every way a
// word sequence can be malformed.
#include "common/body_codec.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/genome_file.h"
#include "common/proto_codec.h"
#include "common/random_creature.h"
#include "common/text_format.h"

namespace molecube {
namespace {

std::vector<uint32_t> Words(std::initializer_list<uint32_t> w) {
  return w;
}

InvalidReason DecodeReason(const std::vector<uint32_t>& words, int gene_length = 30) {
  Genome genome;
  return DecodeBody(words, gene_length, &genome).reason;
}

TEST(BodyCodec, RoundTripsThousandsOfRandomCreatures) {
  RandomCreatureOptions options;
  options.limits = {1, 30, 4};
  options.passive_fraction = 0.2;
  Rng rng(42);
  for (int i = 0; i < 3000; ++i) {
    const Genome genome = RandomCreature(options, rng);
    const std::vector<uint16_t> words = EncodeBody(genome, 30);
    ASSERT_EQ(words.size(), 30u);
    const std::vector<uint32_t> wide(words.begin(), words.end());
    Genome decoded;
    ASSERT_TRUE(DecodeBody(wide, 30, &decoded).ok());
    for (size_t m = 0; m < genome.modules.size(); ++m) {
      decoded.modules[m].gene = genome.modules[m].gene;
    }
    ASSERT_EQ(decoded, genome);

    std::vector<uint32_t> from_hex;
    ASSERT_TRUE(BodyFromHex(BodyToHex(words), &from_hex).ok());
    ASSERT_EQ(from_hex, wide);

    Genome from_proto;
    ASSERT_TRUE(GenomeFromProto(GenomeToProto(genome), 30, &from_proto).ok());
    ASSERT_EQ(from_proto, genome);
    ASSERT_EQ(ParseGenomeText(GenomeToText(genome), "text", 30), genome);
    ASSERT_EQ(ParseGenomeJson(GenomeToJson(genome).dump(), "json", 30), genome);
  }
}

TEST(BodyCodec, WordLayoutIsThePapers) {
  Module m;
  m.type = ModuleType::kPassive;
  m.orientation = 0;
  m.child_mask = 0b100101;
  EXPECT_EQ(EncodeWord(m), 0x1025);
  m.type = ModuleType::kMolecube;
  m.orientation = 3;
  m.child_mask = 0b000010;
  EXPECT_EQ(EncodeWord(m), 0x0302);
}

TEST(BodyCodec, TrailingZeroWordsAreTheUnusedGene) {
  Genome genome;
  ASSERT_TRUE(DecodeBody(Words({0x0001, 0x0100, 0, 0, 0}), 30, &genome).ok());
  EXPECT_EQ(genome.modules.size(), 2u);
}

TEST(BodyCodec, EveryMalformedWordHasItsReason) {
  EXPECT_EQ(DecodeReason({}), InvalidReason::kEmptyBody);
  EXPECT_EQ(DecodeReason({0x10000}), InvalidReason::kWordOutOfRange);
  EXPECT_EQ(DecodeReason({0x2000}), InvalidReason::kReservedModuleType);
  EXPECT_EQ(DecodeReason({0xF000}), InvalidReason::kReservedModuleType);
  EXPECT_EQ(DecodeReason({0x0400}), InvalidReason::kBadOrientation);
  EXPECT_EQ(DecodeReason({0x1100}), InvalidReason::kBadOrientation);
  EXPECT_EQ(DecodeReason({0x0040}), InvalidReason::kUnusedBitsSet);
  EXPECT_EQ(DecodeReason({0x0080}), InvalidReason::kUnusedBitsSet);
  EXPECT_EQ(DecodeReason({0x0003, 0x0000}), InvalidReason::kTruncatedTree);
  EXPECT_EQ(DecodeReason({0x0000, 0x0000, 0x1000}), InvalidReason::kTrailingModules);
  EXPECT_EQ(DecodeReason({0x0001, 0x0000, 0x0000}, 2), InvalidReason::kGeneTooLong);
}

TEST(BodyCodec, MessagesNameTheWord) {
  Genome genome;
  const Validity v = DecodeBody(Words({0x0001, 0x3000}), 30, &genome);
  EXPECT_EQ(v.reason, InvalidReason::kReservedModuleType);
  EXPECT_NE(v.detail.find("word 1"), std::string::npos) << v.detail;
  EXPECT_NE(v.detail.find("type 3"), std::string::npos) << v.detail;
}

TEST(BodyCodec, HexRejectsNonHexAndPartialWords) {
  std::vector<uint32_t> words;
  EXPECT_FALSE(BodyFromHex("00z1", &words).ok());
  EXPECT_FALSE(BodyFromHex("001", &words).ok());
  ASSERT_TRUE(BodyFromHex("0001 1000", &words).ok());
  EXPECT_EQ(words, Words({0x0001, 0x1000}));
}

TEST(ProtoCodec, DirectiveCountMustMatchModules) {
  v1::Genome proto;
  proto.add_body(0x0001);
  proto.add_body(0x0000);
  proto.add_directives();
  Genome genome;
  EXPECT_EQ(GenomeFromProto(proto, 30, &genome).reason, InvalidReason::kDirectiveCountMismatch);
}

}  // namespace
}  // namespace molecube
