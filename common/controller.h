// The controller seam, gene side: what the genome model, the codecs and the
// genetic operators know of a controller. A controller kind registers, from
// its own file pair under common/controllers/, its name, its settings (a
// struct with the schema's defaults, and their codec), a stable numeric id
// for the genome hash, and its genes: how many integer steps a molecube's
// gene holds, each one's range and name, and how a random gene is drawn.
// Everything generic (validity, hashing, the wire and file formats, "change"
// and "smooth change" moves, branch operators that carry genes with their
// modules) is written once against this interface. Its runtime, what turns
// the gene and the sensors into motor targets, registers under the same
// name on the other side of the seam: worker/sim/controller.h. Nothing else
// names a controller: a config holds a ControllerChoice, a genome the name
// of the kind its genes are for.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/genome.h"
#include "common/kind_choice.h"
#include "common/rng.h"

namespace google::protobuf {
class Message;
}

namespace molecube {

struct Validity;  // common/validity.h
struct ControllerSeam;
// A config's controller and its settings: ControllerChoice::Of(NeuralSpec{}).
using ControllerChoice = KindChoice<ControllerSeam>;

// An inclusive range of one gene value's steps.
struct ValueRange {
  int low = 0;
  int high = 0;
};

// A controller's genes, read under its settings (the choice holds this
// kind's own settings struct).
class ControllerGenes {
 public:
  virtual ~ControllerGenes() = default;
  // How many values a molecube's gene holds (a passive module's is empty).
  // At most kMaxGeneValues.
  virtual int GeneSize(const ControllerChoice& spec) const = 0;
  // Value i's range, inclusive, within 16 bits.
  virtual ValueRange Range(int i, const ControllerChoice& spec) const = 0;
  // What value i is, for messages: "term 1: phase_steps".
  virtual std::string ValueName(int i, const ControllerChoice& spec) const = 0;
  // "" when the settings are in range, else the first field that is not,
  // by its schema name, with the range.
  virtual std::string SpecError(const ControllerChoice& spec) const = 0;
  // The largest |target velocity| (rad/s) the controller commands; the
  // rest phase's hold clamps to it too.
  virtual double MaxTargetVelocity(const ControllerChoice& spec) const = 0;
  // A random molecube gene. Default: each value uniform in its range, in
  // value order (SINE's draw, which the golden figures depend on).
  virtual Gene Random(const ControllerChoice& spec, Rng& rng) const;

  // With connectors (SimConfig::connectors, docs/reconfiguration.md) a
  // molecube's gene goes on with this many latch values, which drive its
  // latch; 0: the controller drives none, and a config that turns
  // connectors on with it is refused.
  virtual int LatchGeneSize(const ControllerChoice& spec) const {
    (void)spec;
    return 0;
  }
  // Whether it drives latches with connectors on: by its latch genes, or
  // (EXTERNAL) from outside.
  virtual bool DrivesLatches(const ControllerChoice& spec) const { return LatchGeneSize(spec) > 0; }
  // Latch value i's range and name (i from 0, after GeneSize's values).
  virtual ValueRange LatchRange(int i, const ControllerChoice& spec) const;
  virtual std::string LatchValueName(int i, const ControllerChoice& spec) const;
};

// A molecube's whole gene under a config: the controller's own values, then
// its latch values when latches is on (BodyLimits::latch_genes). What
// validity, the random draws and the operators read.
class GeneShape {
 public:
  GeneShape(const ControllerChoice& spec, bool latches);
  int Size() const { return own_ + latch_; }
  // The controller's own values, before the latch values.
  int OwnSize() const { return own_; }
  ValueRange Range(int i) const;
  std::string ValueName(int i) const;
  // The controller's own random gene (its draw, unchanged), then each latch
  // value uniform in its range.
  Gene Random(Rng& rng) const;

 private:
  const ControllerChoice& spec_;
  const ControllerGenes& genes_;
  int own_, latch_;
};

// What a controller kind registers (RegisterControllerKind).
struct ControllerKind {
  // As configs and genomes name it (SimConfig.controller, Genome.controller):
  // "NEURAL".
  std::string name;
  // The kind's byte in the hash of its genomes (common/hash.h), stable
  // forever: a run's digests are made of these hashes. 0 is SINE's, whose
  // hash holds no such byte; NEURAL is 1, CPG 2. Two kinds may not share one.
  uint8_t hash_id = 0;
  const ControllerGenes* genes = nullptr;
  // The settings as the schema's defaults.
  ControllerChoice (*defaults)() = nullptr;
  // The SimConfig field that holds the settings; "": the name in lower case.
  std::string settings_field = "";
  // The settings from their message, and into it. Null for a controller
  // without settings.
  ControllerChoice (*from_proto)(const google::protobuf::Message& settings) = nullptr;
  void (*to_proto)(const ControllerChoice& spec, google::protobuf::Message* settings) = nullptr;
  // A kind whose genomes predate the generic forms keeps its own (SINE's
  // directives): the genome's hash, and its genes into their v1::Genome
  // message and out of it (the body is decoded first; "" or why the genes
  // do not fit it, naming the module). Null: the generic forms, the hash of
  // GenomeHash and one packed list of steps per module (v1::Genome.genes).
  uint64_t (*hash)(const Genome& genome) = nullptr;
  void (*genes_to_proto)(const Genome& genome, google::protobuf::Message* proto) = nullptr;
  Validity (*genes_from_proto)(const google::protobuf::Message& proto, Genome* genome) = nullptr;
};

// Adds a controller kind; returns true, for a registrar at namespace scope:
//   const bool kRegistered = RegisterControllerKind({...});
// Its file is linked whole (common/CMakeLists.txt), so the registrar runs
// before main in every program. A second kind with the same hash_id is a
// programming error (checked). Not thread-safe: before main, or in a test
// before any thread uses the registry.
bool RegisterControllerKind(const ControllerKind& kind);
// The registered kind of this name, or nullptr.
const ControllerKind* FindControllerKind(std::string_view name);
// The registered kind of this hash id, or nullptr (stores from before the
// names kept the id: v1::Genome.legacy_controller).
const ControllerKind* FindControllerKindById(uint8_t hash_id);
// Every registered kind's name, sorted: "CPG, NEURAL, SINE".
std::vector<std::string> ControllerKindNames();

// The default controller, the paper's: SINE.
ControllerChoice DefaultController();
// The kind of this name with its defaults; an unregistered name gives a
// choice of that name with no settings, which ControllerSpecError refuses.
ControllerChoice ControllerOfName(std::string_view name);
// "" when the controller is registered and its settings are in range, else
// why not, naming the field.
std::string ControllerSpecError(const ControllerChoice& spec);

// The genes of a registered kind. Precondition: registered (the codecs
// and SimConfigError refuse unknown names at the edges).
const ControllerGenes& GenesOf(std::string_view name);
inline const ControllerGenes& GenesOf(const ControllerChoice& spec) {
  return GenesOf(spec.kind());
}

// "" when gene is a valid molecube gene of this shape: its size and every
// value's range; else what is wrong, naming the value.
std::string GeneError(const Gene& gene, const GeneShape& shape);

}  // namespace molecube
