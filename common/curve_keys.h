// CURVE key files: a key pair in NAME.secret (mode 0600; public and secret
// key) and the public key alone in NAME.public, both as Z85 text. Secret
// keys live in files only, never on a command line. Reading and writing
// only; molecube-master keygen makes the keys.
#pragma once

#include <string>
#include <vector>

namespace molecube {

struct CurveKeyPair {
  std::string public_key;  // 40 Z85 characters
  std::string secret_key;  // 40 Z85 characters; "" in a public file
};

// Throws InputError (common/text_format.h) naming the file and the problem:
// missing, unreadable, no key, a key that is not 40 Z85 characters, or a
// secret file that others (not owner, not group) may read.
CurveKeyPair ReadSecretKeyFile(const std::string& path);
std::string ReadPublicKeyFile(const std::string& path);

// An allow-list: a file of public keys (one per line, or .public files'
// key lines), or a folder of *.public files. Throws InputError.
std::vector<std::string> ReadAllowedKeys(const std::string& path);

// Writes PREFIX.secret (0600) and PREFIX.public; refuses to overwrite.
void WriteKeyFiles(const std::string& prefix, const CurveKeyPair& keys);

bool IsZ85Key(const std::string& key);

}  // namespace molecube
