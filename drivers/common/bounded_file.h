#pragma once
/// \file
/// Reading a whole file the program was told to read, bounded: the path must name a regular
/// file (a directory, device, FIFO or socket is named as what it is, never read: /dev/zero would
/// never end), at most `max_bytes` are read (a file larger, or one that grows past the limit while
/// being read, is refused with both sizes), and every error names the file. A FIFO is never
/// opened (opening one for reading blocks until a writer comes).
/// Complexity O(file size); memory: the returned string (the file's size).

#include <cstddef>
#include <string>
#include <string_view>
#include <sys/types.h>

#include "core/status.h"

namespace gw::files {

/// What a stat(2) mode is, for messages: "a directory", "a character device", "a block
/// device", "a FIFO", "a socket", "a symbolic link", "a regular file" or "not a regular file".
[[nodiscard]] const char* DescribeFileKind(mode_t mode);

/// The contents of the regular file at `path`, at most `max_bytes` long. `what` names the file
/// in messages (e.g. "config file"). Errors: kInvalidArgument for an empty path, a path that is
/// not a regular file ("… is a directory") or a file longer than max_bytes; kUnavailable if
/// nothing is there ("… does not exist") or it cannot be opened or read (the OS's reason);
/// kResourceExhausted if the memory for it cannot be had.
[[nodiscard]] Result<std::string> ReadBoundedFile(const std::string& path, std::string_view what,
                                                 std::size_t max_bytes);

}  // namespace gw::files
