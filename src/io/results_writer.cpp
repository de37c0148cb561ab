#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "tethys/results.hpp"

namespace tethys {

namespace fs = std::filesystem;

RunStatistics::RunStatistics(const Model& model, const std::vector<std::string>& cols)
    : pinned_(model.pinned()) {
  auto idx = [&](const std::string& n) {
    const auto it = std::find(cols.begin(), cols.end(), n);
    return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
  };
  i_energy_ = idx("energy_dev_j");
  i_jacobi_ = idx("jacobi_dev_j");
  i_hx_ = idx("angmom_dev_x");
  i_erel_ = idx("energy_rel_j");
  i_hrel_ = idx("angmom_rel");
  for (const LinkModel& l : model.links) {
    if (!l.isTether()) continue;
    i_slack_.push_back(idx(l.name + ".slack"));
    i_tension_.push_back(idx(l.name + ".tension_base_n"));
    i_tension_.push_back(idx(l.name + ".tension_tip_n"));
  }
  slack_prev_.assign(i_slack_.size(), 0.0);
  energy_measure =
      pinned_ ? "Jacobi integral E - n H_z (conserved on a circular orbit)" : "total energy";
  angmom_measure =
      pinned_ ? "angular momentum about Earth's centre (not conserved: the orbit is prescribed)"
              : "angular momentum about Earth's centre";
}

void RunStatistics::add(const std::vector<double>& row) {
  const double e = pinned_ ? row[i_jacobi_] : row[i_energy_];
  if (first_) {
    e0_ = e;
    erel0_ = std::abs(row[i_erel_]);
    hrel0_ = row[i_hrel_];
    for (int i = 0; i < 3; ++i) h0_[i] = row[i_hx_ + i];
    first_ = false;
  }
  energy_drift_rel = std::max(energy_drift_rel, std::abs(e - e0_) / erel0_);
  double dh2 = 0;
  for (int i = 0; i < 3; ++i) dh2 += (row[i_hx_ + i] - h0_[i]) * (row[i_hx_ + i] - h0_[i]);
  angmom_drift_rel = std::max(angmom_drift_rel, std::sqrt(dh2) / hrel0_);
  for (int i : i_tension_) min_tension = std::min(min_tension, row[i]);
  for (size_t k = 0; k < i_slack_.size(); ++k) {
    const double s = row[i_slack_[k]];
    if (s > 0.5 && slack_prev_[k] < 0.5) ++slack_events;
    slack_prev_[k] = s;
  }
}

RunWriter::RunWriter(const std::string& dir, const std::vector<std::string>& columns) : dir_(dir) {
  fs::create_directories(dir);
  fs::remove(fs::path(dir) / "timeseries.csv");
  fs::remove(fs::path(dir) / "summary.json");
  csv_.open(fs::path(dir) / "timeseries.csv.partial");
  if (!csv_) throw std::runtime_error("cannot write to " + dir);
  for (size_t i = 0; i < columns.size(); ++i) csv_ << (i ? "," : "") << columns[i];
  csv_ << '\n';
  csv_.precision(12);
}

void RunWriter::row(const std::vector<double>& v) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) csv_ << ',';
    csv_ << v[i];
  }
  csv_ << '\n';
}

void RunWriter::finish(const std::string& summary_json) {
  csv_.close();
  fs::rename(fs::path(dir_) / "timeseries.csv.partial", fs::path(dir_) / "timeseries.csv");
  const fs::path tmp = fs::path(dir_) / "summary.json.partial";
  {
    std::ofstream s(tmp);
    s << summary_json << '\n';
  }
  fs::rename(tmp, fs::path(dir_) / "summary.json");
}

}  // namespace tethys
