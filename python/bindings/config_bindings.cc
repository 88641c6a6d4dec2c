// molecube.SimConfig and molecube.ExperimentConfig: the C++ configs
// (common/sim_config.h, master/evolution/experiment_config.h) from a text
// file, a string or a dict, checked by the same code as the programs' (an
// error names the field), and back to text or a dict.
#include <filesystem>
#include <string>

#include "python/bindings/bindings.h"
#include <fmt/format.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include "common/config.h"
#include "common/input_error.h"
#include "common/proto_codec.h"
#include "common/sim_config.h"
#include "master/evolution/experiment_config.h"
#include "master/evolution/experiment_config_codec.h"
#include "molecube/v1/experiment.pb.h"
#include "molecube/v1/sim_config.pb.h"

namespace py = pybind11;

namespace molecube::python {

namespace {

std::string ToText(const google::protobuf::Message& message) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(message, &text);
  return text;
}

// A dict, through protobuf's JSON mapping (the schema's field names), into
// the message's text: the text parser and its checks do the rest.
template <typename Message>
std::string DictToText(const py::dict& dict, const std::string& source) {
  const std::string json = py::module_::import("json").attr("dumps")(dict).cast<std::string>();
  Message proto;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  if (auto status = google::protobuf::util::JsonStringToMessage(json, &proto, options);
      !status.ok()) {
    throw InputError(fmt::format("{}: {}", source, std::string(status.message())));
  }
  return ToText(proto);
}

// Protobuf's JSON mapping writes 64-bit integers as strings (a seed,
// "1"): numbers again, field by field of the message's schema.
void Int64sAsNumbers(const google::protobuf::Descriptor* descriptor, const py::dict& dict) {
  using google::protobuf::FieldDescriptor;
  const py::object as_int = py::module_::import("builtins").attr("int");
  for (const auto& [key, value] : dict) {
    const FieldDescriptor* field = descriptor->FindFieldByName(py::str(key).cast<std::string>());
    if (field == nullptr)
      continue;
    const auto type = field->cpp_type();
    if (type == FieldDescriptor::CPPTYPE_INT64 || type == FieldDescriptor::CPPTYPE_UINT64) {
      if (field->is_repeated()) {
        py::list numbers;
        for (const py::handle item : value)
          numbers.append(as_int(item));
        dict[key] = numbers;
      } else {
        dict[key] = as_int(value);
      }
    } else if (type == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (field->is_repeated()) {
        for (const py::handle item : value)
          Int64sAsNumbers(field->message_type(), item.cast<py::dict>());
      } else {
        Int64sAsNumbers(field->message_type(), value.cast<py::dict>());
      }
    }
  }
}

py::dict ToDict(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  py::dict dict = py::module_::import("json").attr("loads")(json).cast<py::dict>();
  Int64sAsNumbers(message.GetDescriptor(), dict);
  return dict;
}

// What both configs share: from a file, text or a dict, to text or a dict,
// equality and pickling, each through the programs' own parser and checks.
// Parse(text, source) parses and checks; Load(path) reads a file; ToProto
// gives the message.
template <typename Config, typename Message, typename Parse, typename Load, typename ToProto>
void AddFormats(py::class_<Config>& cls, const std::string& name, Parse parse, Load load,
                ToProto to_proto, const char* file_doc) {
  cls.def(py::init<>())
      .def_static(
          "from_file",
          [load](const std::filesystem::path& path) {
            RequireFile(path);
            return load(path.string());
          },
          py::arg("path"), file_doc)
      .def_static(
          "from_text",
          [parse, name](const std::string& text) {
            return parse(text, name + ".from_text");
          },
          py::arg("text"), "From protobuf text format.")
      .def_static(
          "from_dict",
          [parse, name](const py::dict& d) {
            const std::string source = name + ".from_dict";
            return parse(DictToText<Message>(d, source), source);
          },
          py::arg("fields"), "From a dict of the schema's fields, nested as the messages are.")
      .def("to_text",
           [to_proto](const Config& c) {
             return ToText(to_proto(c));
           })
      .def("to_dict",
           [to_proto](const Config& c) {
             return ToDict(to_proto(c));
           })
      .def(py::self == py::self)
      .def(py::pickle(
          [to_proto](const Config& c) {
            return ToText(to_proto(c));
          },
          [parse](const std::string& text) {
            return parse(text, "pickle");
          }));
}

}  // namespace

void BindConfigs(py::module_& m) {
  py::class_<SimConfig> sim(m, "SimConfig",
                            "How a creature is simulated and scored (molecube.v1.SimConfig; "
                            "proto/molecube/v1/sim_config.proto documents every field). "
                            "SimConfig() is the defaults.");
  AddFormats<SimConfig, v1::SimConfig>(sim, "SimConfig", &ParseSimConfig, &LoadSimConfigFile,
                                       &SimConfigToProto,
                                       "A sim config text file (what --sim-config takes).");
  sim.def_property_readonly("controller",
                            [](const SimConfig& c) {
                              return c.controller.kind();
                            })
      .def_property_readonly("task",
                             [](const SimConfig& c) {
                               return c.task.kind();
                             })
      .def_property_readonly("trial_count",
                             [](const SimConfig& c) {
                               return c.trials.count;
                             })
      .def_property_readonly("time_step_s",
                             [](const SimConfig& c) {
                               return c.time_step_s;
                             })
      .def_property_readonly("max_modules",
                             [](const SimConfig& c) {
                               return c.max_modules;
                             })
      .def("__repr__", [](const SimConfig& c) {
        return fmt::format("<molecube.SimConfig {}, {}, {} trial(s)>", c.controller.kind(),
                           c.task.kind(), c.trials.count);
      });

  py::class_<ExperimentConfig> experiment(
      m, "ExperimentConfig",
      "An evolution experiment (molecube.v1.ExperimentConfig; "
      "proto/molecube/v1/experiment.proto). ExperimentConfig() is the defaults, the paper's.");
  AddFormats<ExperimentConfig, v1::ExperimentConfig>(
      experiment, "ExperimentConfig", &ParseExperimentConfig, &LoadExperimentConfigFile,
      &ExperimentConfigToProto, "An experiment file (what molecube-master --config takes).");
  experiment
      .def_property_readonly(
          "sim",
          [](const ExperimentConfig& c) {
            return c.sim;
          },
          "Its sim config (a copy).")
      .def_property_readonly("name",
                             [](const ExperimentConfig& c) {
                               return c.name;
                             })
      .def_property_readonly("seed",
                             [](const ExperimentConfig& c) {
                               return c.seed;
                             })
      .def_property_readonly("population_size",
                             [](const ExperimentConfig& c) {
                               return c.population_size;
                             })
      .def_property_readonly("generations",
                             [](const ExperimentConfig& c) {
                               return c.stop.generations;
                             })
      .def("__repr__", [](const ExperimentConfig& c) {
        return fmt::format("<molecube.ExperimentConfig {}: seed {}, {} x {} generations>", c.name,
                           c.seed, c.population_size, c.stop.generations);
      });
}

}  // namespace molecube::python
