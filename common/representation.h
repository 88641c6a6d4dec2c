// The representation seam, settings side: how the simulator builds a
// creature (its bodies, joints and solver), chosen by name. A
// representation kind registers its name and settings (none yet) from its
// own file under common/representations/; its world, the runtime side,
// registers under the same name in worker/sim/creature_world.h. Nothing
// else names a representation: a config holds a RepresentationChoice.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/kind_choice.h"

namespace google::protobuf {
class Message;
}

namespace molecube {

struct RepresentationSeam;
struct SimConfig;
using RepresentationChoice = KindChoice<RepresentationSeam>;

// What a representation kind registers (RegisterRepresentationKind).
struct RepresentationKind {
  // As a config names it (representation): "ARTICULATED". Its settings,
  // if it gets any, are the SimConfig field of this name in lower case.
  std::string name;
  RepresentationChoice (*defaults)() = nullptr;
  // "" when the settings are in range, else the first field that is not,
  // by name. Null: nothing to check.
  std::string (*error)(const RepresentationChoice& representation) = nullptr;
  // The settings from their message and into it; null without settings.
  RepresentationChoice (*from_proto)(const google::protobuf::Message& settings) = nullptr;
  void (*to_proto)(const RepresentationChoice& representation,
                   google::protobuf::Message* settings) = nullptr;
  // "" when the kind can simulate the rest of the config (its task, motor,
  // contacts), else why not, naming what it cannot do. Null: everything.
  std::string (*config_error)(const SimConfig& config) = nullptr;
};

// Adds a kind; returns true, for a registrar at namespace scope in a file
// that is linked whole (common/CMakeLists.txt).
bool RegisterRepresentationKind(const RepresentationKind& kind);
const RepresentationKind* FindRepresentationKind(std::string_view name);
// Every registered kind's name, sorted.
std::vector<std::string> RepresentationKindNames();

// The default: ARTICULATED.
RepresentationChoice DefaultRepresentation();
// The kind of this name with its defaults; an unregistered (or retired)
// name gives a choice of that name with no settings, which
// RepresentationError refuses.
RepresentationChoice RepresentationOfName(std::string_view name);

// "" when the representation is registered and its settings are in range;
// else why not: a retired one with the reason it was retired, an unknown
// one with the registered names.
std::string RepresentationError(const RepresentationChoice& representation);

}  // namespace molecube
