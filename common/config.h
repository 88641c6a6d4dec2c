// Loading the simulation config from protobuf text-format files, checked
// against the documented ranges. Throws InputError (text_format.h) with the
// file, line and field.
#pragma once

#include <string>

#include "common/sim_config.h"

namespace molecube::v1 {
class SimConfig;
}

namespace molecube {

SimConfig ParseSimConfig(const std::string& text, const std::string& source);
// A SimConfig message already parsed (e.g. inside a creature file).
SimConfig CheckedSimConfig(const v1::SimConfig& proto, const std::string& source);
SimConfig LoadSimConfigFile(const std::string& path);

}  // namespace molecube
