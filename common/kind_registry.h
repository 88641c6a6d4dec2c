// The registry of one seam's kinds, by name: what each seam's
// Register/Find/Names functions keep, for the settings side
// (common/task_spec.h, common/representation.h) and the runtime side
// (worker/sim/task.cc, worker/sim/creature_world.cc). Kinds register themselves before main from
// objects in files that are linked whole (common/ and worker/CMakeLists.txt); the map
// is sorted by name, so every listing is in one order whatever order the
// registrars ran in. Not thread-safe: registration ends before main.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace molecube {

template <class Kind>  // Kind has a std::string `name`
class KindRegistry {
 public:
  static bool Register(const Kind& kind) {
    Map()[kind.name] = kind;
    return true;
  }
  static const Kind* Find(std::string_view name) {
    const auto it = Map().find(name);
    return it == Map().end() ? nullptr : &it->second;
  }
  static std::vector<std::string> Names() {
    std::vector<std::string> names;
    for (const auto& [name, kind] : Map())
      names.push_back(name);
    return names;
  }

 private:
  static std::map<std::string, Kind, std::less<>>& Map() {
    static std::map<std::string, Kind, std::less<>> map;
    return map;
  }
};

}  // namespace molecube
