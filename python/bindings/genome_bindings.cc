// molecube.Genome: a creature's body and controller genes (common/genome.h),
// in the project's three formats, drawn at random, and checked.
#include <optional>
#include <string>

#include "python/bindings/bindings.h"
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "common/config.h"
#include "common/genome.h"
#include "common/genome_file.h"
#include "common/hash.h"
#include "common/input_error.h"
#include "common/proto_codec.h"
#include "common/random_creature.h"
#include "common/rng.h"
#include "common/sim_config.h"
#include "common/validity.h"
#include "molecube/v1/genome.pb.h"

namespace py = pybind11;

namespace molecube::python {

namespace {

// The largest body any config accepts (SimConfig::max_modules' range): a
// genome is parsed whole, and checked against a config by validate().
constexpr int kLongestGene = 64;

Genome FromBytes(const py::bytes& bytes) {
  const std::string data = bytes;
  v1::Genome proto;
  if (!proto.ParseFromString(data))
    throw InputError(
        fmt::format("Genome.from_bytes: {} bytes are not a molecube.v1.Genome", data.size()));
  Genome genome;
  if (Validity v = GenomeFromProto(proto, kLongestGene, &genome); !v.ok())
    throw InputError(fmt::format("Genome.from_bytes: {}", v.Message()));
  return genome;
}

py::bytes ToBytes(const Genome& genome) {
  std::string data;
  GenomeToProto(genome).SerializeToString(&data);
  return py::bytes(data);
}

// The controller's default settings, as a config that names only it gives them.
SimConfig ConfigWithController(const std::string& controller) {
  return ParseSimConfig(fmt::format("controller: \"{}\"", controller),
                        fmt::format("controller \"{}\"", controller));
}

Genome RandomGenome(int modules, uint64_t seed, const std::optional<std::string>& controller,
                    const SimConfig* sim_config) {
  const SimConfig config =
      sim_config != nullptr ? *sim_config : ConfigWithController(controller.value_or("SINE"));
  if (sim_config != nullptr && controller && *controller != config.controller.kind()) {
    throw InputError(fmt::format("Genome.random: controller \"{}\" is not the sim config's \"{}\"",
                                 *controller, config.controller.kind()));
  }
  if (modules < 1 || modules > config.max_modules) {
    throw InputError(fmt::format("Genome.random: modules = {} is outside 1..{} (max_modules)",
                                 modules, config.max_modules));
  }
  RandomCreatureOptions options;
  options.limits = config.Limits();
  options.controller = config.controller;
  Rng rng = Rng::ForStream(seed, 0);
  return RandomCreature(modules, options, rng);
}

py::dict ModuleDict(const Module& module) {
  py::dict d;
  d["type"] = module.type == ModuleType::kMolecube ? "MOLECUBE" : "PASSIVE";
  d["orientation"] = static_cast<int>(module.orientation);
  d["child_mask"] = static_cast<int>(module.child_mask);
  d["gene"] = std::vector<int>(module.gene.begin(), module.gene.end());
  return d;
}

}  // namespace

void BindGenome(py::module_& m) {
  py::class_<Genome>(m, "Genome",
                     "A creature: its modules in pre-order and each molecube's controller gene.")
      .def_static(
          "from_json",
          [](const std::string& text) {
            return ParseGenomeJson(text, "Genome.from_json", kLongestGene);
          },
          py::arg("text"), "A genome from its JSON (molecube-sim's genome files).")
      .def_static(
          "from_text",
          [](const std::string& text) {
            return ParseGenomeText(text, "Genome.from_text", kLongestGene);
          },
          py::arg("text"), "A genome from protobuf text format (molecube.v1.Genome).")
      .def_static("from_bytes", &FromBytes, py::arg("data"),
                  "A genome from its protobuf wire bytes (what the master sends a worker).")
      .def_static(
          "random",
          [](int modules, uint64_t seed, const std::optional<std::string>& controller,
             const SimConfig* sim) {
            return RandomGenome(modules, seed, controller, sim);
          },
          py::arg("modules"), py::arg("seed") = 1, py::arg("controller") = py::none(),
          py::arg("sim_config") = nullptr,
          "A random valid creature of exactly `modules` modules, as molecube-sim --random draws "
          "them: the same seed gives the same creature. With sim_config, its controller and "
          "limits (connectors' latch genes included); else controller's (default SINE) defaults.")
      .def("to_json",
           [](const Genome& g) {
             return GenomeToJson(g).dump();
           })
      .def("to_text", &GenomeToText)
      .def("to_bytes", &ToBytes)
      .def(
          "validate",
          [](const Genome& g, const SimConfig* sim) {
            const SimConfig config = sim != nullptr ? *sim : ConfigWithController(g.controller);
            const Validity v = CheckGenome(g, config.Limits(), config.controller);
            return v.ok() ? std::string() : v.Message();
          },
          py::arg("sim_config") = nullptr,
          "\"\" when the genome is valid under the sim config (default: the defaults with the "
          "genome's own controller), else the broken rule, naming the module: "
          "\"cell_collision: module 5 and module 2 both occupy cell (1, 0, 0)\".")
      .def_property_readonly("controller",
                             [](const Genome& g) {
                               return g.controller;
                             })
      .def_property_readonly("module_count",
                             [](const Genome& g) {
                               return static_cast<int>(g.modules.size());
                             })
      .def_property_readonly(
          "modules",
          [](const Genome& g) {
            py::list modules;
            for (const Module& module : g.modules)
              modules.append(ModuleDict(module));
            return modules;
          },
          "Each module as a dict: type, orientation, child_mask, gene (a copy).")
      .def_property_readonly(
          "hash",
          [](const Genome& g) {
            return HashToHex(GenomeHash(g));
          },
          "The genome's hash, as run.db and molecube-sim --json give it.")
      .def(py::self == py::self)
      .def("__repr__",
           [](const Genome& g) {
             return fmt::format("<molecube.Genome {} modules, {}, hash {}>", g.modules.size(),
                                g.controller, HashToHex(GenomeHash(g)));
           })
      .def(py::pickle(
          [](const Genome& g) {
            return ToBytes(g);
          },
          [](const py::bytes& data) {
            return FromBytes(data);
          }));
}

}  // namespace molecube::python
