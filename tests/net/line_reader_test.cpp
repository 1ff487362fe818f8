#include "tankside/net/line_reader.h"

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>

#include "test_output.h"

namespace tankside::net {
namespace {

std::optional<LineReader::Line> readWithin(LineReader& r, int tries = 100) {
  for (int i = 0; i < tries; ++i) {
    if (auto line = r.readLine(std::chrono::milliseconds(50))) return line;
    if (r.ended()) break;
  }
  return std::nullopt;
}

TEST(LineReader, ReadsAPseudoTerminalAndReportsItsDisappearance) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  LineReader reader(slave, 4800);
  EXPECT_TRUE(reader.isTerminal());
  const std::string text = "$HEHDT,1.0,T*00\r\nsecond line\n" + std::string(300, 'x') + "\nthird\n";
  ASSERT_EQ(::write(master, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  auto a = readWithin(reader);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->text, "$HEHDT,1.0,T*00");
  EXPECT_EQ(readWithin(reader)->text, "second line");
  auto long_line = readWithin(reader);
  ASSERT_TRUE(long_line);
  EXPECT_TRUE(long_line->truncated);
  EXPECT_EQ(readWithin(reader)->text, "third");
  ::close(master);
  EXPECT_FALSE(readWithin(reader));
  EXPECT_TRUE(reader.ended());
  EXPECT_NE(reader.endReason().find("disappeared"), std::string::npos) << reader.endReason();
}

TEST(LineReader, ReadsAFileToItsEndAndRefusesAMissingDevice) {
  const auto path = tankside::testing::testOutputDirectory() / "line_reader.txt";
  std::ofstream(path) << "one\ntwo";
  LineReader reader(path.string(), 4800);
  EXPECT_TRUE(reader.isRegularFile());
  EXPECT_EQ(readWithin(reader)->text, "one");
  EXPECT_EQ(readWithin(reader)->text, "two");
  EXPECT_FALSE(readWithin(reader));
  EXPECT_EQ(reader.endReason(), "end of file");
  EXPECT_THROW(LineReader("/dev/no-such-compass", 4800), std::runtime_error);
}

}  // namespace
}  // namespace tankside::net
