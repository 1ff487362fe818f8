#include "tankside/net/curve_keys.h"

#include <sys/stat.h>

#include <array>
#include <chrono>
#include <ctime>
#include <fstream>
#include <sstream>

#include <zmq.h>

namespace tankside::net {

namespace fs = std::filesystem;

CurveKeyPair generateCurveKeyPair() {
  if (zmq_has("curve") == 0) throw KeyFileError("this ZeroMQ library has no CURVE support");
  std::array<char, 41> pub{};
  std::array<char, 41> sec{};
  if (zmq_curve_keypair(pub.data(), sec.data()) != 0) {
    throw KeyFileError(std::string("cannot generate a CURVE key pair: ") + zmq_strerror(zmq_errno()));
  }
  return {std::string(pub.data(), 40), std::string(sec.data(), 40)};
}

bool isCurveKey(const std::string& z85) {
  if (z85.size() != 40) return false;
  std::array<std::uint8_t, 32> bytes{};
  return zmq_z85_decode(bytes.data(), z85.c_str()) != nullptr;
}

std::string publicKeyOf(const std::string& secret_key_z85) {
  if (!isCurveKey(secret_key_z85)) throw KeyFileError("not a CURVE secret key (40 characters of Z85)");
  std::array<char, 41> pub{};
  if (zmq_curve_public(pub.data(), secret_key_z85.c_str()) != 0) {
    throw KeyFileError(std::string("cannot derive the public key: ") + zmq_strerror(zmq_errno()));
  }
  return std::string(pub.data(), 40);
}

namespace {

std::string header(const char* kind) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char when[32];
  std::strftime(when, sizeof(when), "%Y-%m-%d %H:%M:%S", &tm);
  return std::string("#   ****  Generated on ") + when + " UTC by tankside-cli keygen  ****\n" +
         "#   ZeroMQ CURVE " + kind + " Certificate\n";
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c != '"' && c != '\n' && c != '\r') out += c;
  }
  return out + "\"";
}

void writeFile(const fs::path& path, const std::string& text, bool secret) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw KeyFileError("cannot write " + path.string());
  if (secret) ::chmod(path.c_str(), 0600);
  out << text;
  out.close();
  if (!out) throw KeyFileError("cannot write " + path.string());
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

void writeCertificates(const fs::path& base, const CurveKeyPair& keys, const std::string& name) {
  const std::string metadata = "\nmetadata\n    name = " + quoted(name) + "\ncurve\n";
  writeFile(base,
            header("Public") +
                "#   Exchange securely, or use a secure mechanism to verify the contents\n"
                "#   of this file after exchange.\n" +
                metadata + "    public-key = " + quoted(keys.public_key) + "\n",
            false);
  fs::path secret = base;
  secret += "_secret";
  writeFile(secret,
            header("**Secret**") + "#   DO NOT PROVIDE THIS FILE TO OTHER USERS nor change its permissions.\n" +
                metadata + "    public-key = " + quoted(keys.public_key) + "\n    secret-key = " +
                quoted(keys.secret_key) + "\n",
            true);
}

CurveCertificate readCertificate(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw KeyFileError(path.string() + ": cannot open");
  CurveCertificate cert;
  std::string section;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.size() > 4096) throw KeyFileError(path.string() + ":" + std::to_string(number) + ": line too long");
    const std::string text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    const bool indented = !line.empty() && (line.front() == ' ' || line.front() == '\t');
    if (!indented) {
      section = text;
      continue;
    }
    const auto eq = text.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trim(text.substr(0, eq));
    std::string value = trim(text.substr(eq + 1));
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    const std::string where = path.string() + ":" + std::to_string(number) + ": ";
    if (section == "curve" && (key == "public-key" || key == "secret-key")) {
      if (!isCurveKey(value)) throw KeyFileError(where + key + " is not 40 characters of Z85");
      (key == "public-key" ? cert.public_key : cert.secret_key.emplace()) = value;
    } else if (section == "metadata" && key == "name") {
      cert.name = value;
    }
  }
  if (cert.public_key.empty() && cert.secret_key) cert.public_key = publicKeyOf(*cert.secret_key);
  if (cert.public_key.empty()) throw KeyFileError(path.string() + ": no curve public-key (not a ZeroMQ certificate)");
  if (cert.secret_key && publicKeyOf(*cert.secret_key) != cert.public_key) {
    throw KeyFileError(path.string() + ": the public key does not belong to the secret key");
  }
  return cert;
}

std::set<std::string> readAllowList(const fs::path& path) {
  std::error_code ec;
  std::set<std::string> keys;
  if (fs::is_directory(path, ec)) {
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      if (!entry.is_regular_file()) continue;
      const std::string name = entry.path().filename().string();
      if (name.size() >= 7 && name.compare(name.size() - 7, 7, "_secret") == 0) continue;
      keys.insert(readCertificate(entry.path()).public_key);
    }
    if (ec) throw KeyFileError(path.string() + ": " + ec.message());
  } else if (fs::exists(path, ec)) {
    keys.insert(readCertificate(path).public_key);
  } else {
    throw KeyFileError(path.string() + ": no such file or directory");
  }
  if (keys.empty()) throw KeyFileError(path.string() + ": no public certificate to allow");
  return keys;
}

}  // namespace tankside::net
