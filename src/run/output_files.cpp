#include "run/output_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

namespace tethys {

namespace fs = std::filesystem;

namespace {

std::string reason(const std::string& what, const fs::path& file) {
  return "cannot " + what + " " + file.string() + ": " + std::strerror(errno);
}

constexpr int kCreateFlags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;

std::FILE* streamOf(int fd, const fs::path& file) {
  std::FILE* f = ::fdopen(fd, "wb");
  if (f) return f;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  throw WriteError(reason("write", file));
}

}  // namespace

void createOutputFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw WriteError("cannot create the output directory " + dir.string() + ": " + ec.message());
}

OutputFolderLock::OutputFolderLock(const fs::path& dir) {
  createOutputFolder(dir);
  const fs::path file = dir / kOutputLockName;
  // (O_NONBLOCK: a FIFO planted under the name must not hang the open)
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0666);
  if (fd_ < 0) throw WriteError(reason("open the lock file", file));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw WriteError("cannot lock " + dir.string() + ": " + file.string() +
                     " is not a regular file");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int saved = errno;
  ::close(fd_);
  fd_ = -1;
  errno = saved;
  if (saved == EWOULDBLOCK)
    throw OutputBusyError(dir.string() +
                          " is in use: another process is writing into it (it holds " +
                          file.string() + "); wait for it to end or write elsewhere");
  throw WriteError(reason("lock", file));
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // (releases the lock; the file stays: removing it would race)
}

std::FILE* createNewFile(const fs::path& file) {
  if (::unlink(file.c_str()) != 0 && errno != ENOENT) throw WriteError(reason("replace", file));
  const int fd = ::open(file.c_str(), kCreateFlags, 0666);
  if (fd < 0) throw WriteError(reason("create", file));
  return streamOf(fd, file);
}

void writeChecked(std::FILE* f, const void* data, size_t bytes, const fs::path& file) {
  if (std::fwrite(data, 1, bytes, f) != bytes) throw WriteError(reason("write", file));
}

void closeChecked(std::FILE* f, const fs::path& file) {
  const bool flushed = std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;
  if (!flushed) errno = saved;
  if (!flushed || !closed) throw WriteError(reason("write", file));
}

void renameChecked(const fs::path& from, const fs::path& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) throw WriteError(reason("rename", from));
}

namespace {

// Writes text into the open stream f of file and closes it, checked (always closed).
void writeAndClose(std::FILE* f, const fs::path& file, const std::string& text) {
  try {
    writeChecked(f, text.data(), text.size(), file);
  } catch (const WriteError&) {
    std::fclose(f);
    throw;
  }
  closeChecked(f, file);
}

// A file of its own beside DIR/NAME: NAME.partial- and 8 random letters, made exclusively.
std::FILE* createPrivateFile(const fs::path& dir, const std::string& name, fs::path& file) {
  static constexpr char kLetters[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device entropy;
  std::uniform_int_distribution<int> pick(0, static_cast<int>(sizeof kLetters) - 2);
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string suffix(8, 'a');
    for (char& c : suffix) c = kLetters[pick(entropy)];
    file = dir / (name + ".partial-" + suffix);
    const int fd = ::open(file.c_str(), kCreateFlags, 0666);
    if (fd >= 0) return streamOf(fd, file);
    if (errno != EEXIST) throw WriteError(reason("create", file));
  }
  throw WriteError("cannot create a temporary file for " + (dir / name).string() +
                   ": every name tried exists");
}

}  // namespace

void writeNewFile(const fs::path& file, const std::string& text) {
  writeAndClose(createNewFile(file), file, text);
}

void writeFileAtomically(const std::string& dir, const std::string& name, const std::string& text) {
  createOutputFolder(dir);
  fs::path tmp;
  std::FILE* f = createPrivateFile(dir, name, tmp);
  try {
    writeAndClose(f, tmp, text);
    renameChecked(tmp, fs::path(dir) / name);
  } catch (const WriteError&) {
    ::unlink(tmp.c_str());  // (nothing half-written is left under any name)
    throw;
  }
}

}  // namespace tethys
