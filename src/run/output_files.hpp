// Creating result files in a folder the user named, which may hold anything: every file is made
// new (O_CREAT | O_EXCL | O_NOFOLLOW: never through a symlink planted in the folder, never by
// truncating a file another process has open), written, checked, synced and renamed into place,
// so that a file with its final name is whole. A folder that a run writes into is held by an
// exclusive lock for the run's length: a second run into it is refused before it touches
// anything.
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace tethys {

/// A write, flush, sync, rename or close of a run's files that failed (a full disk, a read-only
/// or removed directory, a quota, a symlink where a file is to be made): the run cannot be
/// trusted to be on disk.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The output folder is in use: another process holds its lock (a run writing into it).
class OutputBusyError : public WriteError {
 public:
  using WriteError::WriteError;
};

/// The name of the lock file in an output folder.
inline constexpr char kOutputLockName[] = ".tethys.lock";

/// An exclusive advisory lock (flock) on DIR/.tethys.lock, made with DIR if missing, held until
/// destroyed (or the process ends). Throws OutputBusyError when another process holds it, and
/// WriteError when DIR cannot be made or the lock file cannot be opened as a regular file.
class OutputFolderLock {
 public:
  explicit OutputFolderLock(const std::filesystem::path& dir);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// Creates DIR (and its parents); WriteError naming it if it cannot.
void createOutputFolder(const std::filesystem::path& dir);

/// Removes whatever has the name file (a symlink itself, never its target) and creates file anew
/// for writing; WriteError if it cannot (a directory there, a name planted again in between).
/// For the names a run writes while it holds its folder's lock.
std::FILE* createNewFile(const std::filesystem::path& file);

/// Writes bytes to f; WriteError naming file on a short write.
void writeChecked(std::FILE* f, const void* data, size_t bytes, const std::filesystem::path& file);
/// Flushes, syncs and closes f (always closed); WriteError naming file on any failure.
void closeChecked(std::FILE* f, const std::filesystem::path& file);
/// Renames from to to (replacing a file or symlink there, never writing through it).
void renameChecked(const std::filesystem::path& from, const std::filesystem::path& to);

/// Writes text to the new file `file` (createNewFile), checked and synced.
void writeNewFile(const std::filesystem::path& file, const std::string& text);

/// Writes DIR/NAME (creating DIR) by way of a private temporary file beside it (NAME.partial-
/// and random letters, created exclusively), renamed once complete: a file with its final name
/// is whole, and two processes writing the same name at once each write their own file (the
/// last rename wins). No lock is taken.
void writeFileAtomically(const std::string& dir, const std::string& name, const std::string& text);

}  // namespace tethys
