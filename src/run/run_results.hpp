// Writing a run: DIR/timeseries.csv (one row per output time) and DIR/summary.json.
// While running, rows go to timeseries.csv.partial; only a run that ended (completed, stopped
// with a reported failure, or interrupted by a signal) renames it and writes summary.json, so a
// run that could not finish its files never leaves files that look complete.
#pragma once

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "run/output_files.hpp"
#include "tethys/geometry.hpp"
#include "tethys/invariants.hpp"
#include "tethys/model.hpp"
#include "tethys/modes.hpp"
#include "tethys/simulate.hpp"

namespace tethys {

/// Tracks the quantities of summary.json from the output rows: the drift of the energy statement
/// that applies (energyCheck) over a scale that is never near zero (energyScale plus
/// the work done), the drift of what the angular momentum conserves (angularMomentumCheck)
/// over the largest |H_rel| of the run, tensions and slack.
struct RunStatistics {
  explicit RunStatistics(const Model& model, const std::vector<std::string>& columns);
  void add(const std::vector<double>& row);
  /// An event's change of the model at t (theory.md 7.3-7.4): the rows of the state just
  /// before and just after it (either may be empty: none), which end the power's integral at t
  /// and start it again there, and its impulsive change of the balanced energy [J] (a reel
  /// stopped or started at once, T 71), counted with the work, and of the angular momentum
  /// [kg m^2/s, ECI] (a cut within a tether, T 73), which the drift is counted from.
  void addChange(const std::vector<double>& before, const std::vector<double>& after,
                 double energy_j, const Vec3& angular_momentum_eci = Vec3::Zero());
  EnergyCheck energy_check;
  AngularMomentumCheck angmom_check;
  double energy_drift_rel = 0.0, angmom_drift_rel = 0.0;
  /// [kg m^2/s] largest |change| of the conserved angular momentum, and the largest |H_rel|
  /// (the angular momentum about the centre of mass) that angmom_drift_rel divides it by
  double angmom_drift = 0.0, angmom_scale = 0.0;
  double energy_drift_j = 0.0;  // [J] largest |residual| of the energy statement
  double energy_scale_j = 0.0;  // [J] the scale energy_drift_rel divides by (at the end)
  /// [J] |M v^2/2 - mu M / r| of the reference orbit: the energy whose rounding bounds how well
  /// the relative motion's energy can be followed (about 1e-17 of it per orbit, measured).
  double orbital_energy_j = 0.0;
  double min_tension = 1e300;
  /// [N] The largest push a tension-only tether's end forces carried (T 20a); -1: none is.
  double max_end_push = -1.0;
  int slack_events = 0;
  /// [m] The mean altitude (T 84) at the first and the last row, and their times [s]; NaN
  /// without an environment (the lifetime's figures: theory.md T 85).
  double mean_altitude_first = std::nan(""), mean_altitude_last = std::nan("");
  double t_first = 0.0, t_last = 0.0;
  /// Each part an event made (theory.md 7.4), by its root: the drift of its own angular
  /// momentum and energy deviations (NAME.part_*), from the first row after each change of the
  /// model, where the whole's statement is of them alone (a free system's angular momentum, its
  /// energy with nothing prescribed moving and no damping; NaN otherwise).
  struct PartDrift {
    std::string root;
    int i_hx = 0, i_energy = 0;
    bool started = false;
    double h0[3] = {0, 0, 0}, e0 = 0;
    double angmom_drift = 0.0;  // [kg m^2/s]
    double energy_drift_j = 0.0;
  };
  std::vector<PartDrift> parts;

 private:
  void addToParts(const std::vector<double>& row);
  /// What of a change of the angular momentum (ECI axes: z the Earth's axis) angmom_check
  /// conserves: its axial component, or all of it.
  double conservedChange(const Vec3& dH_eci) const;
  /// [W] What the balance integrates: P - 2 W of a row (with the environment's power).
  double power(const std::vector<double>& row) const;
  /// The trapezoid of the power from the last row's (t_prev_, p_prev_) to (t, p), which it
  /// becomes.
  void integrateTo(double t, double p);
  int i_time_, i_energy_, i_jacobi_, i_hx_, i_erel_, i_krel_, i_hrel_, i_power_, i_env_power_,
      i_dissipation_, i_mass_, i_mean_altitude_;
  double orbit_specific_energy_;  // [J/kg] -mu / (2 a)
  std::vector<int> i_slack_, i_tension_, i_push_;
  std::vector<double> slack_prev_;
  bool first_ = true;
  double e0_ = 0, scale0_ = 0;
  double h0_[3] = {0, 0, 0};
  double t_prev_ = 0, p_prev_ = 0, work_ = 0, work_abs_ = 0;  // int (P - 2 W) dt, int |.| dt
};

/// summary.json of a run (docs/scenario.md), indented: scenario is the file's path as given;
/// interrupted_by names the signal that ended the run early ("SIGINT"), or is null.
std::string runSummaryJson(const Model& model, const SimulationResult& result,
                           const RunStatistics& stats, const std::string& scenario,
                           const char* interrupted_by);

/// A coordinate of configurationInOrbitalFrame that is an angle (.pitch, .roll, .yaw).
bool isAngleCoordinate(const std::string& name);
/// The distinct equilibria's order in reports: taut first, then stable, then by the number of
/// growing modes, then by how many starts found each.
std::vector<size_t> equilibriumOrder(const EquilibriumSearch& search);
/// The --set arguments that start `tethys run` at an equilibrium of this configuration: its
/// angles as the initial values and `initial=equilibrium`, which solves the rest again.
std::vector<std::string> equilibriumRunSets(
    const std::vector<std::pair<std::string, double>>& config);
/// equilibria.json (docs/theory.md 12.4): the search's distinct equilibria in equilibriumOrder
/// (configuration in deg and m, residual, stability, run_with), indented; `starts` counts them
/// all (the scenario's own and the random ones).
std::string equilibriaJson(const Model& model, double t, const EquilibriumSearch& search,
                           const std::string& scenario, int starts, unsigned long long seed);

/// The figures `tethys plot` writes into a run directory (scripts/plot_run.py); a new run
/// removes them so that no figure of an earlier run sits beside new data.
inline const std::vector<std::string> kFigureFiles = {
    "attitude.png", "vibration.png",   "tension.png", "invariants.png",
    "control.png",  "environment.png", "deorbit.png"};

/// The files a run writes, and the `tethys view` page made from them: a new run removes them all
/// first, so that nothing of an earlier run sits beside its results (the .partial files it writes
/// are made anew, createNewFile; a run without geometry removes geometry.bin.partial).
inline const std::vector<std::string> kRunFiles = {
    "timeseries.csv", "summary.json", "summary.json.partial", "geometry.bin",
    "view.html",      "state.json",   "state.json.partial"};

/// Writes DIR/timeseries.csv, DIR/geometry.bin (unless sim.geometry_points is 0) and
/// DIR/summary.json. Every write is checked (WriteError). Rows go to timeseries.csv.partial and
/// geometry.bin.partial; finish() writes summary.json.partial, syncs them all, and only then
/// renames them, the summary last: a file with its final name is complete. The folder's lock
/// (OutputFolderLock) is taken before anything in it is touched and held until the writer is
/// destroyed: a second run into it is refused (OutputBusyError).
class RunWriter {
 public:
  RunWriter(const std::string& dir, const std::vector<std::string>& columns, const Model& model,
            const SimulationSpec& sim, const std::string& scenario);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;
  void row(const std::vector<double>& values);
  /// After row() at an output time: the geometry of the state ws was evaluated at (its
  /// OutputState from OutputTable::row), at every sim.geometry_stride-th output time from the
  /// first.
  void geometry(const Model& model, const Workspace& ws, double t, const OutputState& state);
  /// Closes the time series and the geometry and writes summary.json, and state.json when
  /// state_json is not empty (a run that can be continued).
  void finish(const std::string& summary_json, const std::string& state_json = {});
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  OutputFolderLock lock_;  // (held from before the first file is touched to the end)
  std::FILE* csv_ = nullptr;
  std::FILE* geometry_ = nullptr;
  std::unique_ptr<GeometryLayout> layout_;
  long stride_ = 1, outputs_ = 0;
  std::vector<double> record_;
};

}  // namespace tethys
