// The subcommands of the tethys program (one file each) and what they share.
// Exit codes (documented in README.md and docs/scenario.md):
//   0 done; 1 an unexpected internal error; 2 the input is refused (nothing written);
//   3 the run stopped part way (results up to then kept, summary.json says why);
//   4 the results could not be written (nothing looks complete: no summary.json);
//   128 + signal (130 SIGINT, 143 SIGTERM) interrupted (results up to then kept, summary.json
//   says when).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tethys/checkpoint.hpp"
#include "tethys/model.hpp"
#include "tethys/scenario.hpp"

namespace tethys::app {

inline constexpr int kExitOk = 0, kExitInternal = 1, kExitBadInput = 2, kExitStopped = 3,
                     kExitWriteFailed = 4;

/// A scenario read, compiled and given its initial state.
struct Prepared {
  LoadedScenario scenario;
  Model model;
  VecX y0;
  std::optional<AngleHistory> start_rows;  // a new phase's: the saved run's pitch continuity
};
/// Reads, compiles and builds the initial state; on refused input prints the located error and
/// returns false (the caller exits 2, having written nothing).
bool prepare(const std::string& path, const std::vector<std::string>& sets, Prepared& out);
/// Whether the prepared system is one chain (not in the parts of a new phase after a release or
/// a cut: theory.md 7.4), as the linearization's commands need; prints why not.
bool oneChain(const Prepared& p, const char* command);

/// from_dir not empty: continue the run saved there (DIR/state.json; refused, exit 2, if it does
/// not fit the scenario).
int runCommand(const std::string& scenario, std::string out_dir,
               const std::vector<std::string>& sets, bool quiet, const std::string& from_dir);
int checkCommand(const std::string& scenario, const std::vector<std::string>& sets);
int plotCommand(const std::string& dir);
/// `tethys view DIR`: DIR/view.html from DIR/geometry.bin, at most max_frames frames.
int viewCommand(const std::string& dir, long max_frames);
int modesCommand(const std::string& scenario, const std::string& out_dir,
                 const std::vector<std::string>& sets, bool figure);
int modesSweepCommand(const std::string& scenario, const std::string& out_dir,
                      const std::vector<std::string>& sets, const std::string& sweep, bool figure);
int equilibriaCommand(const std::string& scenario, const std::string& out_dir,
                      const std::vector<std::string>& sets, int starts, unsigned long long seed);

/// Writes dir/name atomically (writeFileAtomically) and says so as "command: dir/name";
/// kExitOk, or kExitWriteFailed with the reason on stderr.
int writeOutput(const std::string& command, const std::string& dir, const std::string& name,
                const std::string& text);

/// Runs scripts/<script_name> (a figure script) on dir with a Python that has matplotlib, its
/// output shown; kExitOk, the script's kExitBadInput (a file it cannot draw, the folder in use)
/// or kExitWriteFailed (a figure not written), or kExitInternal with the reason on stderr (no
/// such Python or script, or the script failed otherwise). `command` names the subcommand.
int drawFigures(const std::string& command, const std::string& script_name, const std::string& dir);

/// Installs SIGINT and SIGTERM handlers that only record the signal (async-signal-safe).
void installStopHandlers();
/// The signal received since installStopHandlers, or 0.
int stopSignal();

}  // namespace tethys::app
