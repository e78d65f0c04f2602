#pragma once
/// \file
/// Files a command was told to write, written so that nothing is lost or half-written:
///  - OutputFile writes NAME.partial-PID next to NAME and renames it onto NAME in Commit (after a
///    checked flush and close), so NAME is the old file or the whole new one, never a cut one
///    (a killed `replay --csv` used to leave a partial CSV in place of the old); destroyed
///    without Commit (a failed or interrupted command), it removes its partial file. A path that
///    is a device or FIFO (/dev/null, a pipe) is written in place.
///  - CheckNotAnInput refuses an output that is one of the command's inputs (`replay S --csv
///    S/joints.csv` overwrote the session's own joints) or an existing file inside an input
///    folder.
/// Host-side only (std::ofstream, POSIX rename); not for the frame path.

#include <fstream>
#include <span>
#include <string>

#include "core/status.h"

namespace gw::host {

class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Creates NAME.partial-PID for `path`. kUnavailable naming `path` if it cannot be created
  /// (a missing folder, no permission).
  [[nodiscard]] Status Open(const std::string& path);
  [[nodiscard]] bool is_open() const { return out_.is_open(); }
  /// The stream to write to (open or not).
  std::ofstream& stream() { return out_; }
  /// Flushes, closes and renames the partial file onto the path. kUnavailable naming the path
  /// on a write, close or rename error (the partial file is then removed); kFailedPrecondition
  /// if not open.
  [[nodiscard]] Status Commit();
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_, partial_;
  std::ofstream out_;
};

/// kInvalidArgument ("--csv S/joints.csv is an input of this command") when `output` is the
/// same file as one of `inputs` (same device and inode), or an existing file inside an input
/// that is a folder; `option` names the output in the message. Paths that do not exist are
/// compared by their absolute, normalised form. OK for an empty output.
[[nodiscard]] Status CheckNotAnInput(const std::string& output, std::span<const std::string> inputs,
                                     const char* option);

}  // namespace gw::host
