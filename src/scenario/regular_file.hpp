// Reading a small file the user named, which may be anything: opened without blocking (a FIFO
// must not hang the reader) and read only if it is a regular file of at most a given size
// (/dev/zero or a huge file would be read until memory ran out).
#pragma once

#include <string>

namespace tethys::detail {

struct RegularFileRead {
  int open_errno = 0;    // errno of the open that failed, or 0
  bool regular = false;  // a regular file
  long long bytes = 0;   // its size [bytes]
  bool read = false;     // regular, at most the limit, and read into text
  std::string text;
};

/// path read as RegularFileRead says (nothing read unless regular and at most max_bytes).
RegularFileRead readRegularFile(const std::string& path, long long max_bytes);

}  // namespace tethys::detail
