#include "common/config.h"

#include <fmt/format.h>

#include "common/proto_codec.h"
#include "common/text_format.h"

namespace molecube {

SimConfig ParseSimConfig(const std::string& text, const std::string& source) {
  v1::SimConfig proto;
  ParseTextFormat(text, source, &proto);
  return CheckedSimConfig(proto, source);
}

SimConfig CheckedSimConfig(const v1::SimConfig& proto, const std::string& source) {
  if (std::string error = RetiredSimConfigFieldError(proto); !error.empty()) {
    throw InputError(fmt::format("{}: {}", source, error));
  }
  if (std::string error = PartnerDecodeError(proto); !error.empty()) {
    throw InputError(fmt::format("{}: {}", source, error));
  }
  SimConfig config = SimConfigFromProto(proto);
  if (std::string error = SimConfigError(config); !error.empty()) {
    throw InputError(fmt::format("{}: {}", source, error));
  }
  return config;
}

SimConfig LoadSimConfigFile(const std::string& path) {
  return ParseSimConfig(ReadFile(path), path);
}

}  // namespace molecube
