#include "common/curve_keys.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <sys/stat.h>

#include "common/text_format.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kZ85Alphabet =
    "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.-:+=^!/*?&<>()[]{}@%$#";

struct ContentLine {
  int number;        // 1-based
  std::string text;  // from its first non-blank character
};

// The lines that are not blank and not '#' comments. (Z85 has '#' and '='
// among its characters, so key values are always quoted.)
std::vector<ContentLine> ContentLines(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::vector<ContentLine> lines;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#')
      continue;
    lines.push_back({number, line.substr(first)});
  }
  return lines;
}

// The quoted value of a line, "" when it has none.
std::string QuotedValue(const std::string& line) {
  const size_t open = line.find('"'), close = line.rfind('"');
  return open != std::string::npos && close > open ? line.substr(open + 1, close - open - 1) : "";
}

// `name = "value"` lines.
std::map<std::string, std::string> ReadFields(const std::string& path) {
  std::map<std::string, std::string> fields;
  for (const auto& [number, line] : ContentLines(path)) {
    const size_t eq = line.find('=');
    const size_t open = line.find('"');
    const size_t close = line.rfind('"');
    if (eq == std::string::npos || open == std::string::npos || close <= open || eq > open) {
      throw InputError(fmt::format("{}:{}: expected name = \"value\"", path, number));
    }
    std::string name = line.substr(0, eq);
    while (!name.empty() && (name.back() == ' ' || name.back() == '\t'))
      name.pop_back();
    fields[name] = QuotedValue(line);
  }
  return fields;
}

std::string Field(const std::map<std::string, std::string>& fields, const std::string& name,
                  const std::string& path) {
  auto it = fields.find(name);
  if (it == fields.end())
    throw InputError(fmt::format("{}: no {} in this key file", path, name));
  if (!IsZ85Key(it->second)) {
    throw InputError(fmt::format("{}: {} is not a CURVE key (40 Z85 characters)", path, name));
  }
  return it->second;
}

}  // namespace

bool IsZ85Key(const std::string& key) {
  return key.size() == 40 && std::all_of(key.begin(), key.end(), [](char c) {
           return kZ85Alphabet.find(c) != std::string_view::npos;
         });
}

CurveKeyPair ReadSecretKeyFile(const std::string& path) {
  struct stat st {};
  // Others must not read it; a group may (a Kubernetes secret volume is
  // readable through the pod's fsGroup).
  if (stat(path.c_str(), &st) == 0 && (st.st_mode & S_IRWXO) != 0) {
    throw InputError(
        fmt::format("{}: a secret key file must be private (chmod 600 {})", path, path));
  }
  const auto fields = ReadFields(path);
  return {Field(fields, "public-key", path), Field(fields, "secret-key", path)};
}

std::string ReadPublicKeyFile(const std::string& path) {
  return Field(ReadFields(path), "public-key", path);
}

std::vector<std::string> ReadAllowedKeys(const std::string& path) {
  std::vector<std::string> keys;
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(path)) {
      if (entry.path().extension() == ".public")
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files)
      keys.push_back(ReadPublicKeyFile(f.string()));
  } else {
    // One quoted key per line: public-key = "KEY" (a .public file's line) or "KEY".
    for (const auto& [number, line] : ContentLines(path)) {
      const std::string key = QuotedValue(line);
      if (!IsZ85Key(key)) {
        throw InputError(
            fmt::format("{}:{}: expected a quoted CURVE public key (40 Z85 "
                        "characters), e.g. public-key = \"...\"",
                        path, number));
      }
      keys.push_back(key);
    }
  }
  if (keys.empty())
    throw InputError(fmt::format("{}: no public keys: nobody could connect", path));
  return keys;
}

void WriteKeyFiles(const std::string& prefix, const CurveKeyPair& keys) {
  const std::string secret = prefix + ".secret", pub = prefix + ".public";
  for (const std::string& p : {secret, pub}) {
    if (fs::exists(p))
      throw InputError(fmt::format("{} exists; refusing to overwrite a key", p));
  }
  {
    // Created private: the secret never exists with wider permissions.
    const mode_t old = umask(077);
    std::ofstream out(secret);
    umask(old);
    out << "# molecube CURVE key pair: keep this file private\n"
        << "public-key = \"" << keys.public_key << "\"\n"
        << "secret-key = \"" << keys.secret_key << "\"\n";
    if (!out)
      throw InputError(fmt::format("{}: write failed", secret));
  }
  fs::permissions(secret, fs::perms::owner_read | fs::perms::owner_write);
  std::ofstream out(pub);
  out << "# molecube CURVE public key: give it to the other side\n"
      << "public-key = \"" << keys.public_key << "\"\n";
  if (!out)
    throw InputError(fmt::format("{}: write failed", pub));
}

}  // namespace molecube
