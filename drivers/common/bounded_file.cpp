#include "common/bounded_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <new>
#include <sys/stat.h>
#include <unistd.h>

namespace gw::files {

const char* DescribeFileKind(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

Result<std::string> ReadBoundedFile(const std::string& path, std::string_view what, std::size_t max_bytes) {
  const std::string name(what);
  if (path.empty()) return InvalidArgument("%s: the path is empty", name.c_str());
  struct stat st = {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) return Unavailable("%s %s does not exist", name.c_str(), path.c_str());
    return Unavailable("%s %s: %s", name.c_str(), path.c_str(), std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    return InvalidArgument("%s %s is %s, not a file", name.c_str(), path.c_str(), DescribeFileKind(st.st_mode));
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    return InvalidArgument("%s %s: %lld bytes, more than the %zu-byte limit", name.c_str(), path.c_str(),
                           static_cast<long long>(st.st_size), max_bytes);
  }
  // O_NONBLOCK: should the path have become a FIFO since the stat, the open does not wait.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return Unavailable("%s %s: cannot open: %s", name.c_str(), path.c_str(), std::strerror(errno));
  struct stat fst = {};
  if (::fstat(fd, &fst) != 0 || !S_ISREG(fst.st_mode)) {
    ::close(fd);
    return InvalidArgument("%s %s is %s, not a file", name.c_str(), path.c_str(), DescribeFileKind(fst.st_mode));
  }
  std::string out;
  try {
    // st_size may be 0 for a file with contents (/proc) or stale: read up to the limit + 1.
    out.resize(static_cast<std::size_t>(fst.st_size) + 1);
  } catch (const std::bad_alloc&) {
    ::close(fd);
    return ResourceExhausted("%s %s: out of memory for %lld bytes", name.c_str(), path.c_str(),
                             static_cast<long long>(fst.st_size));
  }
  std::size_t got = 0;
  for (;;) {
    if (got == out.size()) {
      if (out.size() > max_bytes) break;
      try {
        out.resize(std::min(max_bytes + 1, out.size() * 2 + 4096));
      } catch (const std::bad_alloc&) {
        ::close(fd);
        return ResourceExhausted("%s %s: out of memory", name.c_str(), path.c_str());
      }
    }
    const ssize_t r = ::read(fd, out.data() + got, out.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int err = errno;
      ::close(fd);
      return Unavailable("%s %s: cannot read: %s", name.c_str(), path.c_str(), std::strerror(err));
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  ::close(fd);
  if (got > max_bytes) {
    return InvalidArgument("%s %s: more than the %zu-byte limit (it grew while being read)", name.c_str(),
                           path.c_str(), max_bytes);
  }
  out.resize(got);
  return out;
}

}  // namespace gw::files
