#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "run/geometry_file.hpp"
#include "run/run_results.hpp"

namespace tethys {

namespace fs = std::filesystem;

RunStatistics::RunStatistics(const Model& model, const std::vector<std::string>& cols)
    : energy_check(energyCheck(model)),
      angmom_check(angularMomentumCheck(model)),
      orbit_specific_energy_(-0.5 * model.orbit.mu() / model.orbit.semiMajorAxis()) {
  // A column's index: -1 if it is not there (an environment's), or required.
  auto optional_idx = [&](const std::string& n) {
    const auto it = std::find(cols.begin(), cols.end(), n);
    return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
  };
  auto idx = [&](const std::string& n) {
    const int i = optional_idx(n);
    if (i < 0) throw std::logic_error("no output column " + n);
    return i;
  };
  i_time_ = idx("time_s");
  i_energy_ = idx("energy_dev_j");
  i_jacobi_ = idx("jacobi_dev_j");
  i_hx_ = idx("angmom_dev_x");
  i_erel_ = idx("energy_rel_j");
  i_krel_ = idx("kinetic_rel_j");
  i_hrel_ = idx("angmom_rel");
  i_power_ = idx("power_prescribed_w");
  i_env_power_ = optional_idx("power_environment_w");
  i_dissipation_ = idx("dissipation_w");
  i_mean_altitude_ = optional_idx("mean_altitude_m");
  i_mass_ = idx("mass_kg");
  for (const LinkModel& l : model.links) {
    if (!l.isTether()) continue;
    i_slack_.push_back(idx(l.name + ".slack"));
    i_tension_.push_back(idx(l.name + ".tension_base_n"));
    i_tension_.push_back(idx(l.name + ".tension_tip_n"));
    if (l.tether.tension_only) i_push_.push_back(idx(l.name + ".end_push_n"));
  }
  if (!i_push_.empty()) max_end_push = 0.0;
  slack_prev_.assign(i_slack_.size(), 0.0);
  const std::string suffix = ".part_angmom_dev_x";
  for (size_t i = 0; i < cols.size(); ++i) {
    const std::string& c = cols[i];
    if (c.size() <= suffix.size() || c.compare(c.size() - suffix.size(), suffix.size(), suffix))
      continue;
    PartDrift& p = parts.emplace_back();
    p.root = c.substr(0, c.size() - suffix.size());
    p.i_hx = static_cast<int>(i);
    p.i_energy = idx(p.root + ".part_energy_dev_j");
  }
}

double RunStatistics::conservedChange(const Vec3& dH_eci) const {
  return angmom_check == AngularMomentumCheck::kAxial ? std::abs(dH_eci.z()) : dH_eci.norm();
}

void RunStatistics::addToParts(const std::vector<double>& row) {
  const bool energy = energy_check == EnergyCheck::kEnergy;
  for (PartDrift& p : parts) {
    if (std::isnan(row[p.i_hx])) continue;  // (not separated yet)
    if (!p.started) {
      for (int i = 0; i < 3; ++i) p.h0[i] = row[p.i_hx + i];
      p.e0 = row[p.i_energy];
      p.started = true;
      continue;
    }
    const Vec3 dH(row[p.i_hx] - p.h0[0], row[p.i_hx + 1] - p.h0[1], row[p.i_hx + 2] - p.h0[2]);
    if (angmom_check != AngularMomentumCheck::kNone)
      p.angmom_drift = std::max(p.angmom_drift, conservedChange(dH));
    if (energy) p.energy_drift_j = std::max(p.energy_drift_j, std::abs(row[p.i_energy] - p.e0));
  }
}

double RunStatistics::power(const std::vector<double>& row) const {
  return row[i_power_] + (i_env_power_ >= 0 ? row[i_env_power_] : 0.0) - 2.0 * row[i_dissipation_];
}

void RunStatistics::integrateTo(double t, double p) {
  work_ += 0.5 * (t - t_prev_) * (p + p_prev_);
  work_abs_ += 0.5 * (t - t_prev_) * (std::abs(p) + std::abs(p_prev_));
  t_prev_ = t;
  p_prev_ = p;
}

void RunStatistics::add(const std::vector<double>& row) {
  const bool jacobi = checksJacobi(energy_check);
  const bool balance =
      energy_check == EnergyCheck::kEnergyBalance || energy_check == EnergyCheck::kJacobiBalance;
  const double e = jacobi ? row[i_jacobi_] : row[i_energy_];
  const double t = row[i_time_], p = power(row);
  if (first_) {
    e0_ = e;
    scale0_ = energyScale(row[i_krel_], row[i_erel_]);
    orbital_energy_j = std::abs(row[i_mass_] * orbit_specific_energy_);
    for (int i = 0; i < 3; ++i) h0_[i] = row[i_hx_ + i];
    t_first = t;
    if (i_mean_altitude_ >= 0) mean_altitude_first = row[i_mean_altitude_];
    first_ = false;
  } else if (balance) {
    integrateTo(t, p);
  }
  t_prev_ = t;
  p_prev_ = p;
  t_last = t;
  if (i_mean_altitude_ >= 0) mean_altitude_last = row[i_mean_altitude_];
  energy_scale_j = scale0_ + work_abs_;
  if (energy_check != EnergyCheck::kNone) {
    energy_drift_j = std::max(energy_drift_j, std::abs(e - e0_ - work_));
    if (energy_scale_j > 0.0) energy_drift_rel = energy_drift_j / energy_scale_j;
  }
  // (ECI axes: z is the Earth's axis)
  const Vec3 dH(row[i_hx_] - h0_[0], row[i_hx_ + 1] - h0_[1], row[i_hx_ + 2] - h0_[2]);
  angmom_scale = std::max(angmom_scale, std::abs(row[i_hrel_]));
  if (angmom_check != AngularMomentumCheck::kNone) {
    angmom_drift = std::max(angmom_drift, conservedChange(dH));
    if (angmom_scale > 0.0) angmom_drift_rel = angmom_drift / angmom_scale;
  }
  addToParts(row);
  for (int i : i_tension_) min_tension = std::min(min_tension, row[i]);
  for (int i : i_push_) max_end_push = std::max(max_end_push, row[i]);
  for (size_t k = 0; k < i_slack_.size(); ++k) {
    const double s = row[i_slack_[k]];
    if (s > 0.5 && slack_prev_[k] < 0.5) ++slack_events;
    slack_prev_[k] = s;
  }
}

void RunStatistics::addChange(const std::vector<double>& before, const std::vector<double>& after,
                              double energy_j, const Vec3& angular_momentum_eci) {
  // (the trapezoid up to the change with the power before it, and from it with the power after)
  if (!first_ && !before.empty()) integrateTo(before[i_time_], power(before));
  if (!first_ && !after.empty()) {
    t_prev_ = after[i_time_];
    p_prev_ = power(after);
  }
  work_ += energy_j;
  work_abs_ += std::abs(energy_j);
  for (int i = 0; i < 3; ++i) h0_[i] += angular_momentum_eci[i];
  // (each part's drift counts again from just after the change: a part's invariants jump when a
  // part leaves it)
  for (PartDrift& p : parts) p.started = false;
  if (!after.empty()) addToParts(after);
}

RunWriter::RunWriter(const std::string& dir, const std::vector<std::string>& columns,
                     const Model& model, const SimulationSpec& sim, const std::string& scenario)
    : dir_(dir), lock_(dir), stride_(sim.geometry_stride) {
  // Nothing of an earlier run may stay beside this one's results (the lock is held: no other
  // run is writing them).
  std::error_code ec;
  std::vector<std::string> stale = kRunFiles;
  stale.insert(stale.end(), kFigureFiles.begin(), kFigureFiles.end());
  if (sim.geometry_points == 0) stale.push_back("geometry.bin.partial");
  for (const std::string& f : stale) {
    fs::remove(fs::path(dir) / f, ec);
    if (ec) throw WriteError("cannot remove " + (fs::path(dir) / f).string() + ": " + ec.message());
  }
  const fs::path file = fs::path(dir) / "timeseries.csv.partial";
  csv_ = createNewFile(file);
  std::string header;
  for (size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += '\n';
  writeChecked(csv_, header.data(), header.size(), file);
  if (sim.geometry_points > 0) {
    layout_ = std::make_unique<GeometryLayout>(model, sim.geometry_points, sim.events);
    record_.resize(layout_->recordSize());
    const fs::path gfile = fs::path(dir) / "geometry.bin.partial";
    geometry_ = createNewFile(gfile);
    const std::string preamble = geometryPreamble(model, *layout_, scenario);
    writeChecked(geometry_, preamble.data(), preamble.size(), gfile);
  }
}

RunWriter::~RunWriter() {
  if (csv_) std::fclose(csv_);  // not finished: the .partial files say so
  if (geometry_) std::fclose(geometry_);
}

void RunWriter::geometry(const Model& model, const Workspace& ws, double t,
                         const OutputState& state) {
  if (!geometry_ || outputs_++ % stride_ != 0) return;
  layout_->record(model, ws, t, record_.data(), &state);
  writeChecked(geometry_, record_.data(), record_.size() * sizeof(double),
               fs::path(dir_) / "geometry.bin.partial");
}

void RunWriter::row(const std::vector<double>& v) {
  char buf[32];
  std::string line;
  line.reserve(20 * v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) line += ',';
    const int n = std::snprintf(buf, sizeof buf, "%.12g", v[i]);
    line.append(buf, static_cast<size_t>(n));
  }
  line += '\n';
  writeChecked(csv_, line.data(), line.size(), fs::path(dir_) / "timeseries.csv.partial");
}

void RunWriter::finish(const std::string& summary_json, const std::string& state_json) {
  const fs::path dir(dir_);
  std::FILE* csv = csv_;
  csv_ = nullptr;
  closeChecked(csv, dir / "timeseries.csv.partial");
  std::FILE* geometry = geometry_;
  geometry_ = nullptr;
  if (geometry) closeChecked(geometry, dir / "geometry.bin.partial");
  if (!state_json.empty()) writeNewFile(dir / "state.json.partial", state_json + "\n");
  const fs::path tmp = dir / "summary.json.partial";
  writeNewFile(tmp, summary_json + "\n");
  renameChecked(dir / "timeseries.csv.partial", dir / "timeseries.csv");
  if (geometry) renameChecked(dir / "geometry.bin.partial", dir / "geometry.bin");
  if (!state_json.empty()) renameChecked(dir / "state.json.partial", dir / "state.json");
  renameChecked(tmp, dir / "summary.json");
}

}  // namespace tethys
