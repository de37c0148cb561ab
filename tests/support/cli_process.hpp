// The tethys program started as a user starts it, for the command-line tests: an argument vector
// (never a shell), its output to a log file, its exit code and what it printed.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tethys::test {

struct Invocation {
  int code;  // the exit status, or -1 if it did not exit normally
  std::string out;
};

/// Resource limits of the child [bytes] (0: none). file_size: RLIMIT_FSIZE (ulimit -f), so its
/// writes past it fail as on a full disk; memory: RLIMIT_AS (ulimit -v).
struct Limits {
  long file_size = 0;
  long memory = 0;
};

/// Starts TETHYS_EXE with args, stdout and stderr to log, under limits.
pid_t start(const std::vector<std::string>& args, const std::filesystem::path& log,
            Limits limits = {});
/// Waits for pid (at most timeout_s seconds, then kills it: code -2) and reads its log.
Invocation finish(pid_t pid, const std::filesystem::path& log, double timeout_s = 600);
/// start then finish.
Invocation run(const std::vector<std::string>& args, Limits limits = {}, double timeout_s = 600);
/// A temporary directory of this name, removed (it is not created).
std::filesystem::path freshDir(const std::string& name);
/// DIR/summary.json.
nlohmann::json summary(const std::filesystem::path& dir);
/// The whole file as text.
std::string fileText(const std::filesystem::path& file);

}  // namespace tethys::test
