#pragma once
// CURVE key pairs and the files that hold them, in ZeroMQ's certificate format (the ZPL text
// that zcert writes: a `curve` section with `public-key` and, in the secret file only,
// `secret-key`, each Z85-encoded). `tankside-cli keygen NAME` writes NAME (public, to give
// to the other side) and NAME_secret (to keep).

#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

namespace tankside::net {

class KeyFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;  // Z85, 40 characters
};

// Throws KeyFileError when the library has no CURVE support (libzmq without libsodium).
CurveKeyPair generateCurveKeyPair();
// The public key of a secret key.
std::string publicKeyOf(const std::string& secret_key_z85);
// True for 40 characters of Z85 that decode to 32 bytes.
bool isCurveKey(const std::string& z85);

struct CurveCertificate {
  std::string public_key;
  std::optional<std::string> secret_key;
  std::string name;  // metadata name, when the file has one
};

// Writes `base` and `base`_secret (mode 0600). Throws KeyFileError naming the file.
void writeCertificates(const std::filesystem::path& base, const CurveKeyPair& keys, const std::string& name);
// Reads a public or secret certificate. Throws KeyFileError naming the file, the line and the
// reason.
CurveCertificate readCertificate(const std::filesystem::path& path);
// The public keys allowed to connect: one certificate file, or every regular file of a
// directory that is a certificate (files ending in _secret are skipped). Throws KeyFileError
// for an unreadable path, a bad certificate or an empty list.
std::set<std::string> readAllowList(const std::filesystem::path& path);

}  // namespace tankside::net
