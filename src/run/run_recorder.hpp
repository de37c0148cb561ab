// One run, recorded: what the command line and the Python package do at every output time of a
// simulation and at its end, written once (the callers keep only what is theirs: progress and
// signals, Python's callbacks and time limit).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "run/run_results.hpp"
#include "tethys/checkpoint.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys {

/// At each output time: the output table's row of the state (evaluated in the recorder's own
/// Workspace, made with the run's loads and control law as simulate's is), the run files'
/// row and geometry record when there is an output folder, the run statistics, and the rows
/// themselves when the caller keeps them. At the end: summary.json, which completes the files.
class RunRecorder {
 public:
  /// out_dir empty: no files (RunWriter's lock and checks otherwise: OutputBusyError,
  /// WriteError). scenario_label: summary.json's "scenario". keep_rows: rows() holds them all.
  RunRecorder(const Model& model, const OutputTable& table, const SimulationSpec& sim,
              const std::string& out_dir, const std::string& scenario_label, bool keep_rows,
              const LoadFunction& loads = {}, const ControlFunction& control = {});
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// A continuation's rows: the pitch continued from the saved run's last row (theory.md 7.2).
  void continueFrom(const AngleHistory& rows) { shared_ = continuedFrom(rows); }
  /// The rows from now on are of the change's model (SimulationCallbacks::model_changed: an
  /// event changed the run's model, theory.md 7.3-7.4), of which it keeps a copy; the run
  /// statistics' energy balance takes the change's energy and, from a row of each side's state,
  /// its power up to and from the change.
  void changeModel(const ModelChange& change);
  /// The output callback's work for the state y at t (WriteError if a file cannot take it).
  void record(double t, const double* y);
  /// summary.json of the run as it ended (interrupted_by: the signal's name, or null); the
  /// files are completed with it when there are files, and with state.json when the run can
  /// be continued (result.checkpoint). Returns its text.
  std::string finish(const SimulationResult& result, const char* interrupted_by);
  /// The run's model as its events left it (a release changes the state's layout: the saved
  /// state is of this one).
  const Model& model() const { return changed_ ? *changed_ : model_; }
  /// The time series' pitch continuity at the last row.
  AngleHistory rowsAngles() const { return angleHistory(shared_); }

  /// Every row recorded, row after row (keep_rows), table.columns().size() values each.
  const std::vector<double>& rows() const { return rows_; }

 private:
  const Model& model_;
  std::shared_ptr<const Model> changed_;  // the run's model since an event changed it
  const OutputTable& table_;
  const SimulationSpec& sim_;
  std::string scenario_label_;
  bool keep_rows_;
  std::unique_ptr<RunWriter> writer_;
  RunStatistics stats_;
  Workspace ws_;
  std::vector<double> row_, rows_;
  OutputState shared_;  // (what the row and the geometry record share)
};

}  // namespace tethys
