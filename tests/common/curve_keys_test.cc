// CURVE key files: what keygen writes reads back; bad files name the line
// and the problem; a secret others can read is refused.
#include "common/curve_keys.h"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/text_format.h"

namespace molecube {
namespace {

namespace fs = std::filesystem;

// Two made-up keys of the right shape (40 Z85 characters, '#' and '=' included).
constexpr const char* kPublic = "rq:rM>}U?@Lns47E1%kR.o@n%FcmmsL/@{H8]yf7";
constexpr const char* kSecret = "JTKVSB%%)wK0E.X)V>+}o?pNmC{O&4W4b!Ni{Lh6";

std::string Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("molecube-keys-{}", ::getpid());
  fs::create_directories(dir);
  fs::remove(dir / name);
  return (dir / name).string();
}

std::string ErrorOf(auto&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CurveKeys, WrittenFilesReadBack) {
  const std::string prefix = Scratch("pair");
  fs::remove(prefix + ".secret");
  fs::remove(prefix + ".public");
  WriteKeyFiles(prefix, {kPublic, kSecret});
  struct stat st {};
  ASSERT_EQ(stat((prefix + ".secret").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const CurveKeyPair read = ReadSecretKeyFile(prefix + ".secret");
  EXPECT_EQ(read.public_key, kPublic);
  EXPECT_EQ(read.secret_key, kSecret);
  EXPECT_EQ(ReadPublicKeyFile(prefix + ".public"), kPublic);
  EXPECT_EQ(ReadAllowedKeys(prefix + ".public"), std::vector<std::string>{kPublic});
  EXPECT_NE(ErrorOf([&] {
              WriteKeyFiles(prefix, {kPublic, kSecret});
            }).find("refusing to overwrite"),
            std::string::npos);
}

TEST(CurveKeys, ASecretOthersCanReadIsRefused) {
  const std::string prefix = Scratch("open");
  fs::remove(prefix + ".secret");
  fs::remove(prefix + ".public");
  WriteKeyFiles(prefix, {kPublic, kSecret});
  fs::permissions(prefix + ".secret", fs::perms::others_read, fs::perm_options::add);
  EXPECT_NE(ErrorOf([&] {
              ReadSecretKeyFile(prefix + ".secret");
            }).find("must be private"),
            std::string::npos);
}

TEST(CurveKeys, BadAllowListsNameTheLine) {
  const std::string path = Scratch("allow.txt");
  std::ofstream(path) << "# workers\npublic-key = \"" << kPublic << "\"\n\"short\"\n";
  const std::string e = ErrorOf([&] {
    ReadAllowedKeys(path);
  });
  EXPECT_NE(e.find("allow.txt:3: expected a quoted CURVE public key"), std::string::npos) << e;
  std::ofstream(path, std::ios::trunc) << "# nobody\n";
  EXPECT_NE(ErrorOf([&] {
              ReadAllowedKeys(path);
            }).find("no public keys"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ReadPublicKeyFile(path);
            }).find("no public-key"),
            std::string::npos);
}

TEST(CurveKeys, Z85Shape) {
  EXPECT_TRUE(IsZ85Key(kPublic));
  EXPECT_FALSE(IsZ85Key("abc"));
  EXPECT_FALSE(IsZ85Key(std::string(39, 'a') + "\""));
}

}  // namespace
}  // namespace molecube
