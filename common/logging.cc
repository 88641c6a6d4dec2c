#include "common/logging.h"

#include <cstdlib>
#include <stdexcept>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace molecube {

void SetUpLogging(const std::string& level) {
  std::string wanted = level;
  if (wanted.empty()) {
    const char* env = std::getenv("MOLECUBE_LOG");
    wanted = env != nullptr ? env : "info";
  }
  const spdlog::level::level_enum parsed = spdlog::level::from_str(wanted);
  if (parsed == spdlog::level::off && wanted != "off") {
    throw std::invalid_argument("unknown log level '" + wanted +
                                "' (trace, debug, info, warn, error, off)");
  }
  auto logger = spdlog::stderr_color_mt("molecube");
  spdlog::set_default_logger(logger);
  spdlog::set_level(parsed);
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
}

}  // namespace molecube
