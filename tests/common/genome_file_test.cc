// Genome files: the shipped examples load; truncated, garbled and
// out-of-range files fail with a message that names the problem.
#include "common/genome_file.h"

#include <gtest/gtest.h>

#include "common/text_format.h"
#include "common/validity.h"

namespace molecube {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    if (text.find('{') == 0) {
      ParseGenomeJson(text, "g.json", 30);
    } else {
      ParseGenomeText(text, "g.pbtxt", 30);
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GenomeFile, ExamplesLoadAndAreValid) {
  for (const char* name : {"single", "passive_block", "walker", "limits"}) {
    const Genome g =
        LoadGenomeFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/" + name + ".pbtxt", 30);
    EXPECT_TRUE(CheckGenome(g, {1, 30, 4}, DefaultController()).ok()) << name;
  }
}

TEST(GenomeFile, TruncatedFile) {
  // Cut in the middle of a directive.
  const std::string e =
      ErrorOf("body: 0x0001\nbody: 0x0000\ndirectives { terms { amplitude_steps: 3");
  EXPECT_NE(e.find("g.pbtxt:3:"), std::string::npos) << e;
}

TEST(GenomeFile, TruncatedBody) {
  const std::string e = ErrorOf("body: 0x0003\nbody: 0x0000\ndirectives {}\ndirectives {}\n");
  EXPECT_NE(e.find("truncated_tree"), std::string::npos) << e;
}

TEST(GenomeFile, GarbledFile) {
  EXPECT_NE(ErrorOf("\x01\x02garbage{{").find("g.pbtxt:1:"), std::string::npos);
  EXPECT_NE(ErrorOf("{\"body\": \"0000\", \"directives\": [").find("not valid JSON"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"body\": 5}").find("g.json"), std::string::npos);
}

TEST(GenomeFile, OutOfRangeValues) {
  EXPECT_NE(ErrorOf("body: 0x10000\ndirectives {}").find("word_out_of_range"), std::string::npos);
  EXPECT_NE(ErrorOf("body: -1\n").find("g.pbtxt:1:"), std::string::npos);
  EXPECT_NE(ErrorOf("body: 0x0000\n").find("directive_count_mismatch"), std::string::npos);
  EXPECT_NE(ErrorOf("{\"body\": \"00g0\", \"directives\": [[]]}").find("not a hex digit"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"body\": \"0000\", \"directives\": [[[1, 2]]]}").find("sine term"),
            std::string::npos);
}

TEST(GenomeFile, EmptyAndMissingFiles) {
  EXPECT_THROW(LoadGenomeFile("/nonexistent.pbtxt", 30), InputError);
}

// Found by fuzz_genome: a number too large for a double is a JSON error
// (nlohmann's out_of_range), not a crash.
TEST(GenomeFile, JsonNumberOutOfRange) {
  const std::string e = ErrorOf(R"({"body": "0000", "directives": [[[1e999999, 0, 0]]]})");
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
}

}  // namespace
}  // namespace molecube
