// Writing a run: DIR/timeseries.csv (one row per output time) and DIR/summary.json.
// While running, rows go to timeseries.csv.partial; only a run that ended (completed or stopped
// with a reported failure) renames it and then writes summary.json, so an interrupted run never
// leaves files that look complete.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "tethys/model.hpp"
#include "tethys/simulate.hpp"

namespace tethys {

/// Tracks the quantities of summary.json from the output rows.
struct RunStatistics {
  explicit RunStatistics(const Model& model, const std::vector<std::string>& columns);
  void add(const std::vector<double>& row);
  double energy_drift_rel = 0.0, angmom_drift_rel = 0.0;
  double min_tension = 1e300;
  int slack_events = 0;
  std::string energy_measure, angmom_measure;

 private:
  int i_energy_, i_jacobi_, i_hx_, i_erel_, i_hrel_;
  std::vector<int> i_slack_, i_tension_;
  std::vector<double> slack_prev_;
  bool first_ = true;
  bool pinned_;
  double e0_ = 0, erel0_ = 0, hrel0_ = 0;
  double h0_[3] = {0, 0, 0};
};

class RunWriter {
 public:
  RunWriter(const std::string& dir, const std::vector<std::string>& columns);
  void row(const std::vector<double>& values);
  /// Closes the time series and writes summary.json (atomically).
  void finish(const std::string& summary_json);
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::ofstream csv_;
};

}  // namespace tethys
