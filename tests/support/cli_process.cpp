#include "cli_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tethys::test {

namespace fs = std::filesystem;

pid_t start(const std::vector<std::string>& args, const fs::path& log, Limits limits) {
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
    for (const auto& [resource, bytes] :
         {std::pair{RLIMIT_FSIZE, limits.file_size}, {RLIMIT_AS, limits.memory}})
      if (bytes > 0) {
        const rlimit limit{static_cast<rlim_t>(bytes), static_cast<rlim_t>(bytes)};
        ::setrlimit(resource, &limit);
      }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out);
  if (pid < 0) throw std::runtime_error("fork failed");
  return pid;
}

Invocation finish(pid_t pid, const fs::path& log, double timeout_s) {
  int status = 0;
  for (double waited = 0; ::waitpid(pid, &status, WNOHANG) == 0; waited += 0.01) {
    if (waited > timeout_s) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return {-2, fileText(log)};
    }
    ::usleep(10000);
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, fileText(log)};
}

Invocation run(const std::vector<std::string>& args, Limits limits, double timeout_s) {
  const fs::path log =
      fs::temp_directory_path() / ("tethys_cli_test_" + std::to_string(::getpid()) + ".log");
  return finish(start(args, log, limits), log, timeout_s);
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
