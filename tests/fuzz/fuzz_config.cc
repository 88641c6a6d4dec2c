// libFuzzer target: any text as an experiment config file. Parsing and the
// checks either accept it or throw InputError with a message; never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/config.h"
#include "common/text_format.h"
#include "master/evolution/experiment_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)molecube::ParseExperimentConfig(text, "fuzz.pbtxt");
  } catch (const molecube::InputError&) {
  }
  try {
    (void)molecube::ParseSimConfig(text, "fuzz.pbtxt");
  } catch (const molecube::InputError&) {
  }
  return 0;
}
