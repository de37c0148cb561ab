// `tethys plot DIR`: runs scripts/plot_run.py with a Python that has matplotlib. Programs are
// started with an argument vector (posix_spawn), never through a shell: the directory name is
// the user's and may hold any character.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "commands.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace tethys::app {

namespace {

// Runs argv[0] (a path, or a name looked up on PATH) with the arguments, stdout and stderr
// inherited unless quiet; returns its exit status, or -1 if it could not start or did not exit
// normally.
int spawnAndWait(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string findPython() {
  // Debian's interpreter first: the python3 first on PATH may be another one without matplotlib.
  for (const char* p : {"/usr/bin/python3", "/usr/local/bin/python3", "python3"})
    if (spawnAndWait({p, "-c", "import matplotlib"}, true) == 0) return p;
  return {};
}

// scripts/<name> beside the program (installed or built) or in the source tree; the run
// figures' script may be replaced by TETHYS_PLOT_SCRIPT.
std::string figureScript(const std::string& name) {
  if (const char* env = std::getenv("TETHYS_PLOT_SCRIPT"); env && name == "plot_run.py") return env;
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  for (const fs::path& p :
       {exe.parent_path() / "../share/tethys" / name, exe.parent_path() / "../scripts" / name,
        fs::path(TETHYS_SOURCE_DIR) / "scripts" / name})
    if (fs::exists(p)) return fs::weakly_canonical(p).string();
  return {};
}

}  // namespace

int drawFigures(const std::string& command, const std::string& script_name,
                const std::string& dir) {
  const std::string py = findPython(), script = figureScript(script_name);
  if (py.empty()) {
    std::cerr << "tethys " << command
              << ": no Python with matplotlib found (apt-get install python3-matplotlib)\n";
    return kExitInternal;
  }
  if (script.empty()) {
    std::cerr << "tethys " << command << ": cannot find " << script_name << "\n";
    return kExitInternal;
  }
  std::fflush(stdout);  // (our lines before the script's)
  // (the scripts exit as the program does: 2 a file they cannot draw, 4 a figure not written)
  const int rc = spawnAndWait({py, script, dir}, false);
  return rc == kExitOk || rc == kExitBadInput || rc == kExitWriteFailed ? rc : kExitInternal;
}

int plotCommand(const std::string& dir) {
  if (!fs::exists(fs::path(dir) / "timeseries.csv")) {
    std::cerr << "tethys plot: " << dir << " has no timeseries.csv (run `tethys run` first)\n";
    return kExitBadInput;
  }
  return drawFigures("plot", "plot_run.py", dir);
}

}  // namespace tethys::app
