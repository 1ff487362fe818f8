#include "tankside/net/curve_keys.h"

#include <gtest/gtest.h>

#include <fstream>

#include "test_output.h"

namespace tankside::net {
namespace {

namespace fs = std::filesystem;

TEST(CurveKeys, CertificatesRoundTripAndTheAllowListSkipsSecrets) {
  const fs::path dir = tankside::testing::testOutputDirectory() / "curve_keys";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const CurveKeyPair a = generateCurveKeyPair();
  const CurveKeyPair b = generateCurveKeyPair();
  EXPECT_NE(a.public_key, b.public_key);
  EXPECT_EQ(publicKeyOf(a.secret_key), a.public_key);
  writeCertificates(dir / "a", a, "a");
  writeCertificates(dir / "b", b, "b");
  const CurveCertificate pub = readCertificate(dir / "a");
  EXPECT_EQ(pub.public_key, a.public_key);
  EXPECT_FALSE(pub.secret_key);
  EXPECT_EQ(pub.name, "a");
  const CurveCertificate sec = readCertificate(dir / "a_secret");
  ASSERT_TRUE(sec.secret_key);
  EXPECT_EQ(*sec.secret_key, a.secret_key);
  const auto allowed = readAllowList(dir);
  EXPECT_EQ(allowed, (std::set<std::string>{a.public_key, b.public_key}));
}

TEST(CurveKeys, BadFilesAreRefusedWithFileAndLine) {
  const fs::path dir = tankside::testing::testOutputDirectory() / "curve_keys_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "short") << "curve\n    public-key = \"tooshort\"\n";
  try {
    readCertificate(dir / "short");
    FAIL() << "a short key was accepted";
  } catch (const KeyFileError& e) {
    EXPECT_NE(std::string(e.what()).find("short:2:"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "empty") << "# nothing\n";
  EXPECT_THROW(readCertificate(dir / "empty"), KeyFileError);
  EXPECT_THROW(readCertificate(dir / "missing"), KeyFileError);
  EXPECT_THROW(readAllowList(dir / "missing"), KeyFileError);
}

}  // namespace
}  // namespace tankside::net
