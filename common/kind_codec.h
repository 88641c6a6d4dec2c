// The settings of a seam's kinds on the wire: each kind's settings are a
// field of the message that names the kind (TaskSpec.push for PUSH,
// SimConfig.neural for NEURAL, ExperimentConfig.map_elites for MAP_ELITES),
// written and read through the kind's own codec. Shared by the codecs of
// every seam (common/proto_codec.cc, master/evolution/experiment_config.cc).
#pragma once

#include <cctype>
#include <string>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include "common/check.h"

namespace molecube {

// The field of `message` that holds the settings of a kind: its name in
// lower case (TaskSpec.push for PUSH), unless it names another
// (ControllerKind::settings_field), or nullptr.
template <class Kind>
const google::protobuf::FieldDescriptor* SettingsField(const google::protobuf::Descriptor* message,
                                                       const Kind& kind) {
  std::string field = kind.name;
  if constexpr (requires { kind.settings_field; }) {
    if (!kind.settings_field.empty())
      field = kind.settings_field;
  }
  for (char& ch : field)
    ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return message->FindFieldByName(field);
}

// Writes a kind's settings into their field of `message`, when it has any.
template <class Kind, class Choice>
void SettingsToProto(const Kind* kind, const Choice& choice, google::protobuf::Message* message) {
  if (kind == nullptr || kind->to_proto == nullptr)
    return;  // unregistered (SimConfigError refuses it) or without settings
  const google::protobuf::FieldDescriptor* field = SettingsField(message->GetDescriptor(), *kind);
  MOLECUBE_CHECK(field != nullptr, "{} has no field for the settings of {}",
                 message->GetDescriptor()->full_name(), kind->name);
  kind->to_proto(choice, message->GetReflection()->MutableMessage(message, field));
}

// The choice a message names: the kind's settings from their field (the
// schema's defaults where a field is not set), or for an unregistered name
// a choice of that name for SimConfigError to refuse by name. Other kinds'
// settings are not read: files before these codecs wrote every task's.
template <class Kind, class Choice>
Choice SettingsFromProto(const Kind* kind, const std::string& name,
                         const google::protobuf::Message& message) {
  if (kind == nullptr)
    return Choice::Unregistered(name);
  if (kind->from_proto == nullptr)
    return kind->defaults();
  const google::protobuf::FieldDescriptor* field = SettingsField(message.GetDescriptor(), *kind);
  MOLECUBE_CHECK(field != nullptr, "{} has no field for the settings of {}",
                 message.GetDescriptor()->full_name(), kind->name);
  return kind->from_proto(message.GetReflection()->GetMessage(message, field));
}

}  // namespace molecube
