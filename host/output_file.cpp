#include "host/output_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace gw::host {
namespace fs = std::filesystem;

OutputFile::~OutputFile() {
  if (out_.is_open()) out_.close();
  if (!partial_.empty()) std::remove(partial_.c_str());
}

Status OutputFile::Open(const std::string& path) {
  if (out_.is_open()) return FailedPrecondition("%s: already open", path_.c_str());
  path_ = path;
  partial_.clear();
  // A device or FIFO (/dev/null, /dev/full, a pipe to a reader) is written as it is: it has no
  // contents to keep, and renaming a file onto it would replace the device.
  struct stat st = {};
  const bool special = ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
  if (special && S_ISDIR(st.st_mode)) return InvalidArgument("cannot write %s: it is a directory", path.c_str());
  const std::string target = special ? path : path + ".partial-" + std::to_string(::getpid());
  out_.open(target, std::ios::binary | std::ios::trunc);
  if (!out_) {
    const int e = errno;
    return Unavailable("cannot write %s: %s", path.c_str(), std::strerror(e));
  }
  if (!special) partial_ = target;
  return Status::Ok();
}

Status OutputFile::Commit() {
  if (!out_.is_open()) return FailedPrecondition("%s: not open", path_.c_str());
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  Status s;
  if (!written || out_.fail()) {
    s = Unavailable("write error on %s", path_.c_str());
  } else if (partial_.empty()) {
    return Status::Ok();  // a device or FIFO, written in place
  } else if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    s = Unavailable("cannot rename onto %s: %s", path_.c_str(), std::strerror(e));
  } else {
    partial_.clear();  // committed: nothing to remove
    return Status::Ok();
  }
  if (!partial_.empty()) std::remove(partial_.c_str());
  partial_.clear();
  return s;
}

namespace {

// Symbolic links resolved where the path exists, the rest normalised.
fs::path Normal(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return (ec ? fs::path(p) : a).lexically_normal();
}

// Is `inner` (normalised) inside folder `outer` (normalised)?
bool Inside(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return i != inner.end();
}

}  // namespace

Status CheckNotAnInput(const std::string& output, std::span<const std::string> inputs, const char* option) {
  if (output.empty()) return Status::Ok();
  struct stat out_st = {};
  const bool out_exists = ::stat(output.c_str(), &out_st) == 0;
  const fs::path out_path = Normal(output);
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    struct stat in_st = {};
    const bool in_exists = ::stat(in.c_str(), &in_st) == 0;
    const bool same = out_exists && in_exists ? out_st.st_dev == in_st.st_dev && out_st.st_ino == in_st.st_ino
                                              : out_path == Normal(in);
    const bool in_folder = out_exists && in_exists && S_ISDIR(in_st.st_mode) && Inside(out_path, Normal(in));
    if (same || in_folder) {
      return InvalidArgument("%s %s is %s this command reads: not overwritten", option, output.c_str(),
                             same ? "an input" : "a file of the session");
    }
  }
  return Status::Ok();
}

}  // namespace gw::host
