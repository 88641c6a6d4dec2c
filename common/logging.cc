#include "common/logging.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace molecube {

namespace {

std::atomic<bool> g_live_line{false};

// stderr with colours, but a live progress line on the terminal is erased
// before a log line is written, so the two never mix; the line is redrawn
// at its next update.
class LiveLineAwareSink : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (g_live_line.exchange(false)) {
      std::fputs("\r\x1b[K", stderr);
    }
    inner_.log(msg);
  }
  void flush_() override { inner_.flush(); }
  void set_pattern_(const std::string& pattern) override { inner_.set_pattern(pattern); }
  void set_formatter_(std::unique_ptr<spdlog::formatter> formatter) override {
    inner_.set_formatter(std::move(formatter));
  }

 private:
  spdlog::sinks::stderr_color_sink_st inner_;
};

}  // namespace

void SetLiveLineDrawn(bool drawn) {
  g_live_line = drawn;
}

void SetUpLogging(const std::string& level) {
  std::string wanted = level;
  if (wanted.empty()) {
    // NOLINTNEXTLINE(concurrency-mt-unsafe): nothing calls setenv
    const char* env = std::getenv("MOLECUBE_LOG");
    wanted = env != nullptr ? env : "info";
  }
  const spdlog::level::level_enum parsed = spdlog::level::from_str(wanted);
  if (parsed == spdlog::level::off && wanted != "off") {
    throw std::invalid_argument("unknown log level '" + wanted +
                                "' (trace, debug, info, warn, error, off)");
  }
  auto logger = std::make_shared<spdlog::logger>("molecube", std::make_shared<LiveLineAwareSink>());
  spdlog::set_default_logger(logger);
  spdlog::set_level(parsed);
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
}

}  // namespace molecube
