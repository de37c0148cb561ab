#include "cli_process.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tethys::test {

namespace fs = std::filesystem;

pid_t start(const std::vector<std::string>& args, const fs::path& log, long file_size_limit) {
  std::vector<std::string> all = {TETHYS_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) throw std::runtime_error("cannot open " + log.string());
  const pid_t pid = ::fork();
  if (pid == 0) {  // (the child: only async-signal-safe calls until exec)
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
    if (file_size_limit > 0) {
      const rlimit limit{static_cast<rlim_t>(file_size_limit),
                         static_cast<rlim_t>(file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out);
  if (pid < 0) throw std::runtime_error("fork failed");
  return pid;
}

Invocation finish(pid_t pid, const fs::path& log) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, fileText(log)};
}

Invocation run(const std::vector<std::string>& args, long file_size_limit) {
  const fs::path log =
      fs::temp_directory_path() / ("tethys_cli_test_" + std::to_string(::getpid()) + ".log");
  return finish(start(args, log, file_size_limit), log);
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tethys_cli_" + name);
  fs::remove_all(d);
  return d;
}

nlohmann::json summary(const fs::path& dir) {
  std::ifstream f(dir / "summary.json");
  return nlohmann::json::parse(f);
}

std::string fileText(const fs::path& file) {
  std::ifstream f(file);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace tethys::test
