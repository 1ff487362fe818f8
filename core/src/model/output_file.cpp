#include "tankside/core/model/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "tankside/core/model/input_file.h"

namespace tankside::core {

void refuseOverwritingInputs(const std::filesystem::path& output,
                             const std::vector<std::filesystem::path>& inputs,
                             std::string_view what) {
  struct stat st {};
  if (::stat(output.c_str(), &st) != 0) return;  // nothing there yet: nothing to overwrite
  if (!S_ISREG(st.st_mode)) {
    throw OutputFileError(output.string() + ": the " + std::string(what) +
                          (S_ISDIR(st.st_mode) ? " is a directory" : " is not a regular file") +
                          "; nothing written");
  }
  const FileIdentity out_id{static_cast<std::uint64_t>(st.st_dev),
                            static_cast<std::uint64_t>(st.st_ino)};
  for (const auto& input : inputs) {
    if (fileIdentity(input) == out_id) {
      throw OutputFileError(output.string() + ": the " + std::string(what) + " is the input " +
                            input.string() + " (same file); refusing to overwrite it");
    }
  }
}

OutputFile::OutputFile(std::filesystem::path path,
                       const std::vector<std::filesystem::path>& inputs, std::string_view what)
    : path_(std::move(path)) {
  refuseOverwritingInputs(path_, inputs, what);
  const std::filesystem::path dir = path_.has_parent_path() ? path_.parent_path() : ".";
  // Hidden, beside the destination: the rename stays on one file system.
  std::string name = ".";
  name.append(path_.filename().string());
  name.append(".tmp-XXXXXX");
  std::string pattern = (dir / name).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) {
    throw OutputFileError(path_.string() + ": cannot create the " + std::string(what) + ": " +
                          std::strerror(errno));
  }
  ::fchmod(fd, 0644);
  ::close(fd);
  temporary_ = pattern;
}

OutputFile::~OutputFile() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }
}

void OutputFile::commit() {
  std::error_code ec;
  std::filesystem::rename(temporary_, path_, ec);
  if (ec) {
    std::filesystem::remove(temporary_, ec);
    throw OutputFileError(path_.string() + ": cannot move the finished file into place: " +
                          ec.message());
  }
  committed_ = true;
}

void writeOutputFile(const std::filesystem::path& path, std::string_view content,
                     const std::vector<std::filesystem::path>& inputs, std::string_view what) {
  OutputFile file(path, inputs, what);
  {
    std::ofstream out(file.temporaryPath(), std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw OutputFileError(path.string() + ": cannot write the " + std::string(what));
  }
  file.commit();
}

}  // namespace tankside::core
