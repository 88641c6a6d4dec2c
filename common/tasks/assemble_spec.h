// ASSEMBLE's settings: the C++ mirror of molecube.v1.AssembleSpec, whose
// comments give each field's unit and range (the defaults here equal the
// schema's). The task itself is worker/sim/tasks/assemble_task.cc.
#pragma once

namespace molecube {

struct AssembleSpec {
  static constexpr const char* kKind = "ASSEMBLE";
  int copies = 2;
  double gap_modules = 2.0;
  double weld_weight = 10.0;
  double hold_weight = 10.0;
  friend bool operator==(const AssembleSpec&, const AssembleSpec&) = default;
};

}  // namespace molecube
