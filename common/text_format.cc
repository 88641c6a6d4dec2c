#include "common/text_format.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include "common/legacy_kind_names.h"

namespace molecube {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(
        fmt::format("{}: cannot open: {}", path, std::generic_category().message(errno)));
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad())
    throw InputError(
        fmt::format("{}: read failed: {}", path, std::generic_category().message(errno)));
  return content.str();
}

namespace {

class CollectErrors : public google::protobuf::io::ErrorCollector {
 public:
  explicit CollectErrors(std::string source) : source_(std::move(source)) {}
  void AddError(int line, int column, const std::string& message) override {
    if (!first_.empty())
      return;  // the first error is the one to fix
    // The parser counts from 0; editors count from 1.
    first_ = fmt::format("{}:{}:{}: {}", source_, line + 1, column + 1, message);
  }
  const std::string& first() const { return first_; }

 private:
  std::string source_;
  std::string first_;
};

}  // namespace

void ParseTextFormat(const std::string& text, const std::string& source,
                     google::protobuf::Message* message) {
  CollectErrors errors(source);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(QuoteLegacyKindNames(text), message)) {
    throw InputError(errors.first().empty()
                         ? fmt::format("{}: not a valid {} in protobuf text format", source,
                                       message->GetTypeName())
                         : errors.first());
  }
}

}  // namespace molecube
