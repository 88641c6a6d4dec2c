// Tasks made of stages (docs/tasks.md, "Stages"): the paper's "sequence of
// simpler tasks". A task whose settings list stages scores them in order:
// the weights of the stages it completed, plus the progress in the one it
// is in. Every stage but the last ends at its condition and is worth its
// weight, its progress running from 0 to it, so the fitness is continuous
// where one stage ends and the next begins. The last stage is open: its
// progress is its weight times its measure (module units), unbounded, as a
// task's own fitness is. The C++ mirror of molecube.v1.StageSpec; which
// kinds a task offers, and what each measures, its own docs say.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

namespace molecube {

struct StageSpec {
  std::string kind;           // as the config spells it: "REACH_BOX"
  double weight = 1.0;        // what completing it is worth, or the open stage's scale
  double goal_modules = 1.0;  // where it ends, per kind (docs/tasks.md)
  friend bool operator==(const StageSpec&, const StageSpec&) = default;
};

// "" when every stage is of one of `kinds` and its numbers are in range,
// else the first that is not, named as the config spells it
// ("task.push.stages[1].kind = \"FLY\" is not a stage of PUSH (REACH_BOX,
// PUSH_BOX)"). field: the settings' prefix ("task.push"); task: its name.
std::string StagesError(const std::string& field, const std::string& task,
                        const std::vector<StageSpec>& stages,
                        std::initializer_list<const char*> kinds);

}  // namespace molecube
