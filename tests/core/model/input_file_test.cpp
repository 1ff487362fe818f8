// Inputs that are not files (FIFO, device, directory) and outputs that would overwrite inputs.
#include "tankside/core/model/input_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tankside/core/model/output_file.h"

namespace tankside::core {
namespace {

namespace fs = std::filesystem;

class FileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tankside_input_file_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name, const std::string& content) {
    std::ofstream(dir_ / name, std::ios::binary) << content;
    return dir_ / name;
  }
  std::string contentOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(FileTest, ReadsARegularFileWhole) {
  EXPECT_EQ(readInputFile(file("a.txt", "hello"), "preset"), "hello");
}

TEST_F(FileTest, RefusesAFifoWithoutBlocking) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // With no writer an open without O_NONBLOCK would wait for ever; this must return at once.
  const std::string m = messageOf([&] { readInputFile(fifo, "preset"); });
  EXPECT_NE(m.find("FIFO"), std::string::npos) << m;
  EXPECT_EQ(m.rfind(fifo.string() + ": ", 0), 0u) << m;
  EXPECT_THROW(checkInputFile(fifo, "log", 100), InputFileError);
}

TEST_F(FileTest, RefusesACharacterDeviceAndADirectory) {
  EXPECT_NE(messageOf([] { readInputFile("/dev/zero", "calibration file"); }).find("character device"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { readInputFile(dir_, "preset"); }).find("directory"), std::string::npos);
}

TEST_F(FileTest, RefusesAFileBeyondItsSizeLimit) {
  const std::string m = messageOf([&] { readInputFile(file("big", std::string(1001, 'x')), "preset", 1000); });
  EXPECT_NE(m.find("1001 bytes is larger than the limit of 1000"), std::string::npos) << m;
}

TEST(Excerpt, CutsLongTokensAndShowsWhatWasCut) {
  EXPECT_EQ(excerpt("short"), "short");
  const std::string cut = excerpt(std::string(10'000'000, 'a'), 10);
  EXPECT_EQ(cut, "aaaaaaaaaa...(+9999990 chars)");
  EXPECT_EQ(excerpt("a\nb\x01", 10), "a?b?");
}

TEST_F(FileTest, OutputRefusesTheInputThroughASymlinkAndAHardLink) {
  const fs::path log = file("log.mcap", "precious");
  fs::create_symlink(log, dir_ / "alias.mcap");
  fs::create_hard_link(log, dir_ / "twin.mcap");
  for (const fs::path& out : {log, dir_ / "alias.mcap", dir_ / "twin.mcap"}) {
    const std::string m = messageOf([&] { writeOutputFile(out, "garbage", {log}); });
    EXPECT_NE(m.find("refusing to overwrite"), std::string::npos) << out << ": " << m;
  }
  // The input given through a link is the same file too.
  EXPECT_THROW(writeOutputFile(log, "garbage", {dir_ / "alias.mcap"}), OutputFileError);
  EXPECT_EQ(contentOf(log), "precious");
}

TEST_F(FileTest, OutputAppearsOnlyWhenCommittedAndLeavesNoTemporary) {
  const fs::path out = file("result.csv", "old");
  {
    OutputFile f(out);
    std::ofstream(f.temporaryPath()) << "half";
    EXPECT_EQ(contentOf(out), "old");  // not yet in place
  }  // dropped without commit(): the old file stays
  EXPECT_EQ(contentOf(out), "old");
  writeOutputFile(out, "new");
  EXPECT_EQ(contentOf(out), "new");
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    static_cast<void>(entry);
    ++files;
  }
  EXPECT_EQ(files, 1u);  // no temporary left beside it
}

TEST_F(FileTest, OutputRefusesADirectory) {
  const std::string m = messageOf([&] { writeOutputFile(dir_, "x"); });
  EXPECT_NE(m.find("is a directory"), std::string::npos) << m;
}

}  // namespace
}  // namespace tankside::core
