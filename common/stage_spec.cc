#include "common/stage_spec.h"

#include <algorithm>

#include <fmt/format.h>

#include "common/range_check.h"

namespace molecube {

std::string StagesError(const std::string& field, const std::string& task,
                        const std::vector<StageSpec>& stages,
                        std::initializer_list<const char*> kinds) {
  constexpr size_t kMostStages = 32;
  if (stages.size() > kMostStages)
    return fmt::format("{}.stages has {} stages, at most {}", field, stages.size(), kMostStages);
  for (size_t i = 0; i < stages.size(); ++i) {
    const StageSpec& stage = stages[i];
    const std::string name = fmt::format("{}.stages[{}]", field, i);
    if (std::none_of(kinds.begin(), kinds.end(), [&](const char* kind) {
          return stage.kind == kind;
        })) {
      return fmt::format("{}.kind = \"{}\" is not a stage of {} ({})", name, stage.kind, task,
                         fmt::join(kinds, ", "));
    }
    if (std::string error = Positive((name + ".weight").c_str(), stage.weight, 1000);
        !error.empty())
      return error;
    if (std::string error = Positive((name + ".goal_modules").c_str(), stage.goal_modules, 1000);
        !error.empty())
      return error;
  }
  return "";
}

}  // namespace molecube
