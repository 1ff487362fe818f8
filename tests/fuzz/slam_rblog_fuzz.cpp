// libFuzzer target: arbitrary bytes as a small rblog log, through the whole `slam` path of
// tankside-cli (reader, pipeline, filter, metrics, JSON) for each filter in turn. Run with
// -timeout and -rss_limit_mb (see CMakeLists.txt): a slow or memory-hungry input is a finding
// as surely as a crash. The command may refuse its input (exit 1) but must not crash or throw.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_app.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;  // small inputs: the cost must be bounded per line
  static const std::string path = "/tmp/tankside_slam_fuzz_" + std::to_string(::getpid()) + ".rblog";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  // The size picks the filter and whether ids are used (the bytes themselves must stay free
  // to be a log), so one corpus covers every filter.
  const char* filters[] = {"ekf", "fastslam", "deadreckon"};
  std::vector<std::string> args = {"slam", path, "--filter", filters[size % 3], "--seed", "1",
                                   "--set", "fastslam.particles=20"};
  if ((size / 3) % 2 == 1) args.push_back("--known-ids");
  std::ostringstream out;
  std::ostringstream err;
  const int code = tankside::cli::runCli(args, out, err);
  if (code != 0 && code != 1) {
    std::fprintf(stderr, "exit %d: %s\n", code, err.str().c_str());
    std::abort();  // 2 is bad usage, which these arguments are not
  }
  return 0;
}
