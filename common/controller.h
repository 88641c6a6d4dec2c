// The controller seam, gene side: what the genome model, the codecs and the
// genetic operators know of a controller. A controller defines the gene of
// a molecube (how many integer steps, each one's range and name) and how a
// random gene is drawn; everything generic (validity, hashing, the wire and
// file formats, "change" and "smooth change" moves, branch operators that
// carry genes with their modules) is written once against this interface.
// Its runtime, what turns the gene and the sensors into motor targets, is
// the other half of the seam: worker/sim/controller.h.
//
// One file pair per controller under common/controllers/, registered in
// controller.cc; a test can register its own (tests/common/toy_controller_test.cc).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "common/controllers/cpg_genes.h"
#include "common/controllers/neural_genes.h"
#include "common/directive.h"
#include "common/genome.h"
#include "common/rng.h"

namespace molecube {

// Which controller drives the motors, and the settings of each (only the
// chosen one's matter). Mirrors molecube.v1.SimConfig's controller fields.
struct ControllerSpec {
  ControllerType type = ControllerType::kSine;
  DirectiveSpec directives;  // SINE
  NeuralSpec neural;         // NEURAL
  CpgSpec cpg;               // CPG
  ControllerSpec() = default;
  // The paper's controller: SINE with these directives.
  ControllerSpec(const DirectiveSpec& sine) : directives(sine) {}  // NOLINT: implicit on purpose
  friend bool operator==(const ControllerSpec&, const ControllerSpec&) = default;
};

// An inclusive range of one gene value's steps.
struct ValueRange {
  int low = 0;
  int high = 0;
};

class ControllerGenes {
 public:
  virtual ~ControllerGenes() = default;
  // The schema's enum name, e.g. "SINE".
  virtual const char* Name() const = 0;
  // How many values a molecube's gene holds under spec (a passive module's
  // is empty). At most kMaxGeneValues.
  virtual int GeneSize(const ControllerSpec& spec) const = 0;
  // Value i's range, inclusive, within 16 bits.
  virtual ValueRange Range(int i, const ControllerSpec& spec) const = 0;
  // What value i is, for messages: "term 1: phase_steps".
  virtual std::string ValueName(int i, const ControllerSpec& spec) const = 0;
  // "" when this controller's part of the spec is in range, else the first
  // field that is not, by its schema name, with the range.
  virtual std::string SpecError(const ControllerSpec& spec) const = 0;
  // The largest |target velocity| (rad/s) the controller commands; the
  // rest phase's hold clamps to it too.
  virtual double MaxTargetVelocity(const ControllerSpec& spec) const = 0;
  // A random molecube gene. Default: each value uniform in its range, in
  // value order (SINE's draw, which the golden figures depend on).
  virtual Gene Random(const ControllerSpec& spec, Rng& rng) const;
};

// The registered controller of this type, or nullptr.
const ControllerGenes* FindController(ControllerType type);
// The registered controller of this type. Precondition: registered (the
// codecs refuse unknown types at the edges).
const ControllerGenes& GenesOf(ControllerType type);
// Adds (or replaces) a controller. The built-in ones are registered before
// main; a test adds its own with this. Not thread-safe: call before any
// thread uses the registry.
void RegisterController(ControllerType type, const ControllerGenes* genes);

// "SINE", "NEURAL", "CPG", or "controller 7" for an unregistered type.
std::string ControllerName(ControllerType type);
// The type of a registered controller's name, or nullopt.
std::optional<ControllerType> ParseControllerName(std::string_view name);

// "" when gene is a valid molecube gene under spec: its size and every
// value's range; else what is wrong, naming the value.
std::string GeneError(const Gene& gene, const ControllerSpec& spec);

}  // namespace molecube
