#include "scenario/regular_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

namespace tethys::detail {

RegularFileRead readRegularFile(const std::string& path, long long max_bytes) {
  RegularFileRead r;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    r.open_errno = errno;
    return r;
  }
  struct stat st {};
  r.regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  r.bytes = r.regular ? static_cast<long long>(st.st_size) : 0;
  if (r.regular && r.bytes <= max_bytes) {
    r.text.resize(static_cast<size_t>(r.bytes));
    size_t got = 0;
    while (got < r.text.size()) {
      const ssize_t n = ::read(fd, r.text.data() + got, r.text.size() - got);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += static_cast<size_t>(n);
    }
    r.text.resize(got);  // (a file that shrank while read: what it held)
    r.read = true;
  }
  ::close(fd);
  return r;
}

}  // namespace tethys::detail
