#include "common/check.h"

#include <cstdio>
#include <cstdlib>

#include <spdlog/spdlog.h>

namespace molecube {

void CheckFailed(const char* file, int line, const char* condition, const std::string& detail) {
  spdlog::default_logger()->flush();  // what was logged before comes first
  std::fprintf(stderr, "%s:%d: check failed: %s: %s\n", file, line, condition, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace molecube
