// The kinds a seam's settings directory declares, one per file, named as
// the file: common/tasks/push_spec.cc is PUSH. The registry tests compare
// what registered with these, so a kind the static link dropped fails them
// and a new kind needs no test edit.
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

namespace molecube {

// dir: relative to the source tree ("common/tasks"); suffix: what ends the
// name of a kind's file there. Sorted.
inline std::vector<std::string> KindsOfSettingsFiles(const std::string& dir,
                                                     const std::string& suffix = "_spec.cc") {
  std::vector<std::string> kinds;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MOLECUBE_SOURCE_DIR) + "/" + dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= suffix.size() || !name.ends_with(suffix))
      continue;
    std::string kind = name.substr(0, name.size() - suffix.size());
    for (char& ch : kind)
      ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    kinds.push_back(kind);
  }
  std::sort(kinds.begin(), kinds.end());
  return kinds;
}

}  // namespace molecube
