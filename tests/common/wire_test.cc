// The encodings on the master's hot path: a frame of tasks built the way the
// worker pool builds it (on an arena, its tasks borrowing genome messages that
// are reused) must decode to exactly the message it stands for, on many
// random creatures.
#include "common/wire.h"

#include <google/protobuf/arena.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "common/proto_codec.h"
#include "common/random_creature.h"

namespace molecube {
namespace {

using google::protobuf::util::MessageDifferencer;

std::vector<Genome> RandomGenomes(int count, uint64_t seed) {
  RandomCreatureOptions options;
  options.limits = {1, 30, 4};
  options.passive_fraction = 0.2;
  Rng rng(seed);
  std::vector<Genome> genomes;
  for (int i = 0; i < count; ++i)
    genomes.push_back(RandomCreature(options, rng));
  return genomes;
}

TEST(Wire, AReusedGenomeMessageHoldsOnlyTheLastGenome) {
  const std::vector<Genome> genomes = RandomGenomes(500, 7);
  v1::Genome reused;
  for (const Genome& genome : genomes) {
    GenomeToProto(genome, &reused);
    ASSERT_TRUE(MessageDifferencer::Equals(reused, GenomeToProto(genome)));
    Genome back;
    ASSERT_TRUE(GenomeFromProto(reused, 30, &back).ok());
    ASSERT_EQ(back, genome);
  }
}

TEST(Wire, AFrameOfBorrowedGenomesDecodesToTheSameTasks) {
  const std::vector<Genome> genomes = RandomGenomes(640, 11);
  google::protobuf::Arena genomes_arena;
  std::vector<v1::Genome*> protos;
  for (const Genome& genome : genomes) {
    protos.push_back(google::protobuf::Arena::CreateMessage<v1::Genome>(&genomes_arena));
    GenomeToProto(genome, protos.back());
  }
  for (size_t begin = 0; begin < genomes.size(); begin += 64) {
    google::protobuf::Arena arena;
    auto* envelope = google::protobuf::Arena::CreateMessage<v1::Envelope>(&arena);
    v1::TaskBatch* batch = envelope->mutable_task_batch();
    batch->set_run_id("run");
    v1::Envelope expected;
    expected.set_protocol_version(kProtocolVersion);
    v1::TaskBatch* copy = expected.mutable_task_batch();
    copy->set_run_id("run");
    for (size_t g = begin; g < begin + 64; ++g) {
      v1::Task* task = batch->add_tasks();
      task->set_task_id(g);
      task->unsafe_arena_set_allocated_genome(protos[g]);
      v1::Task* plain = copy->add_tasks();
      plain->set_task_id(g);
      *plain->mutable_genome() = GenomeToProto(genomes[g]);
    }
    const std::string frame = EncodeEnvelope(*envelope);
    for (v1::Task& task : *batch->mutable_tasks())
      (void)task.unsafe_arena_release_genome();
    v1::Envelope decoded;
    std::string error;
    ASSERT_TRUE(DecodeEnvelope(frame, &decoded, &error)) << error;
    EXPECT_EQ(decoded.protocol_version(), kProtocolVersion);
    ASSERT_TRUE(MessageDifferencer::Equals(decoded, expected)) << decoded.DebugString();
    // As protobuf's own serializer lays it out: the version (field 1) first,
    // which peers that peek at the frame's head rely on.
    ASSERT_EQ(frame, expected.SerializeAsString());
  }
  // The borrowed messages are still the batch's, intact.
  for (size_t g = 0; g < genomes.size(); ++g)
    ASSERT_TRUE(MessageDifferencer::Equals(*protos[g], GenomeToProto(genomes[g])));
}

TEST(Wire, AnEnvelopeThatNamesAVersionIsSentWithOurs) {
  v1::Envelope envelope;
  envelope.set_protocol_version(kProtocolVersion + 7);
  envelope.mutable_heartbeat();
  v1::Envelope decoded;
  std::string error;
  ASSERT_TRUE(DecodeEnvelope(EncodeEnvelope(envelope), &decoded, &error)) << error;
  EXPECT_EQ(decoded.protocol_version(), kProtocolVersion);
  EXPECT_TRUE(decoded.has_heartbeat());
}

TEST(Wire, AGenomeWithMoreTermsThanADirectiveHoldsIsRefused) {
  Genome one{{Module{}}};
  one.modules[0].gene = SineGene({{1, 1, 1}});
  v1::Genome proto = GenomeToProto(one);
  for (int i = 0; i < kMaxSineTerms; ++i)
    *proto.mutable_directives(0)->add_terms() = proto.directives(0).terms(0);
  Genome decoded;
  const Validity v = GenomeFromProto(proto, 30, &decoded);
  EXPECT_EQ(v.reason, InvalidReason::kWrongTermCount);
  EXPECT_NE(v.Message().find("9 terms"), std::string::npos) << v.Message();
  EXPECT_TRUE(decoded.modules.empty());
}

}  // namespace
}  // namespace molecube
