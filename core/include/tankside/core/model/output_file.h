#pragma once
// Writing a result file so that a failure never leaves half a file where a good one was, and
// so that no command ever writes over one of its own inputs.
//
// The content goes to a temporary file in the destination's directory (same file system, so
// the rename is atomic) and commit() renames it into place. An OutputFile destroyed without
// commit() removes its temporary and leaves any previous file as it was. Before anything is
// written, the destination is compared with every input by device and inode, so a symlink or
// a hard link to an input is refused as surely as the input's own name.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tankside::core {

class OutputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws OutputFileError when `output` names one of `inputs` (the same file through any link)
// or an existing directory or special file. `what` names the output in the message.
void refuseOverwritingInputs(const std::filesystem::path& output,
                             const std::vector<std::filesystem::path>& inputs,
                             std::string_view what = "output");

class OutputFile {
 public:
  // Checks as refuseOverwritingInputs() does and creates the temporary. Throws
  // OutputFileError naming the path.
  explicit OutputFile(std::filesystem::path path,
                      const std::vector<std::filesystem::path>& inputs = {},
                      std::string_view what = "output");
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Where to write until commit(); it exists (empty) from construction on.
  const std::filesystem::path& temporaryPath() const { return temporary_; }

  // Renames the temporary into place. Throws OutputFileError (and removes the temporary).
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

// Writes `content` to `path` through an OutputFile.
void writeOutputFile(const std::filesystem::path& path, std::string_view content,
                     const std::vector<std::filesystem::path>& inputs = {},
                     std::string_view what = "output");

}  // namespace tankside::core
