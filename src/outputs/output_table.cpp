// The output table (docs/scenario.md, "Outputs"): one list of columns, each a name, its unit and
// the getter that computes it from a row's context, so that names, units and values cannot
// disagree.
#include <algorithm>
#include <cmath>
#include <limits>

#include "chain/passes.hpp"
#include "chain/workspace.hpp"
#include "compile/compile.hpp"
#include "outputs/place.hpp"
#include "tethys/environment.hpp"
#include "tethys/orbit.hpp"
#include "tethys/outputs.hpp"

namespace tethys {

/// What every getter of one row reads, computed once per row.
struct OutputTable::Row {
  const Model& model;
  const Workspace& ws;
  double t;
  const OutputState& shared;        // the invariants, L, the angles and the tethers' outputs
  std::vector<int> link;            // per planned link: its index in the model, or -1
  std::vector<double> yaw_deg;      // per body: the 3-2-1 yaw relative to L
  std::vector<Vec3> joint_force_L;  // per link: jointForce in orbital axes [N]
  Vec3 H_eci, Hdev_eci;             // angular momentum and its deviation, ECI axes
  Geodetic cm_geodetic;             // the centre of mass over the ellipsoid (environment on)
  OrbitalElements cm_elements;      // its osculating orbit in ECI (environment on)
  OrbitalElements cm_mean;          // its mean orbit (T 84; environment on)
  /// Per planned part (part_roots_): its invariants (null while its root hangs from a tether),
  /// its centre of mass's osculating orbit (ECI) and place (environment on).
  struct Part {
    const Invariants* inv = nullptr;
    Vec3 H_dev_eci = Vec3::Zero();
    OrbitalElements elements;
    Geodetic geodetic;
  };
  std::vector<Part> parts;
};

namespace {

using Row = OutputTable::Row;

}  // namespace

void OutputTable::add(std::string name, std::string unit, Getter get) {
  names_.push_back(std::move(name));
  columns_.push_back({names_.back(), std::move(unit), std::move(get)});
}

void OutputTable::addLinkColumn(int slot, std::string name, std::string unit, LinkGetter get) {
  add(std::move(name), std::move(unit), [slot, get = std::move(get)](const Row& r) {
    const int k = r.link[slot];
    return k < 0 ? std::numeric_limits<double>::quiet_NaN() : get(r, k);
  });
}

void OutputTable::addLinkColumns(const Model& model, const LinkModel& lm, int slot) {
  // (each getter reads link k of the row's model: the slot's link there, NaN while it has none)
  auto add = [this, slot](std::string name, std::string unit, LinkGetter get) {
    addLinkColumn(slot, std::move(name), std::move(unit), std::move(get));
  };
  const std::string& n = lm.name;
  auto angle = [&](const char* suffix, double LinkAngles::*field) {
    add(n + suffix, "deg",
        [field](const Row& r, int k) { return r.shared.angles[k].*field * kRadToDeg; });
  };
  angle(".pitch_deg", &LinkAngles::pitch);
  angle(".roll_deg", &LinkAngles::roll);
  if (!lm.isTether()) {
    add(n + ".yaw_deg", "deg", [](const Row& r, int k) { return r.yaw_deg[k]; });
    // A body's thrusters and attitude hold (theory.md 5.8), as applied.
    for (size_t i = 0; i < lm.rigid.thrusters.size(); ++i)
      add(n + ".thrust_" + lm.rigid.thrusters[i].name + "_n", "N",
          [i](const Row& r, int k) { return r.ws.data().links[k].actuation.thrust[i]; });
    if (lm.rigid.attitude_hold.enabled) {
      add(n + ".attitude_error_deg", "deg", [](const Row& r, int k) {
        return r.ws.data().links[k].actuation.attitude_error * kRadToDeg;
      });
      const char* axis[] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a)
        add(n + ".hold_torque_" + axis[a] + "_n_m", "N m",
            [a](const Row& r, int k) { return r.ws.data().links[k].actuation.hold_torque_B[a]; });
    }
  } else {
    angle(".vertical_angle_deg", &LinkAngles::from_vertical);
    add(n + ".length_m", "m", [](const Row& r, int k) { return r.ws.data().links[k].tether.l; });
    // (a bead tether has no modal coordinates, and always a strain: theory.md 15)
    const bool modes = !lm.isBeads();
    const ModalIntegrals* mi = modes ? &lm.tether.modal() : nullptr;
    auto modal = [&](const char* what, int count, int (ModalIntegrals::*index)(int) const) {
      for (int j = 0; j < count; ++j) {
        const int i = (mi->*index)(j);
        add(n + "." + what + std::to_string(j + 1) + "_m", "m",
            [i](const Row& r, int k) { return r.ws.data().links[k].tether.delta[i]; });
      }
    };
    if (modes) {
      modal("long", mi->nx, &ModalIntegrals::modeX);
      modal("inplane", mi->ny, &ModalIntegrals::modeY);
      modal("outplane", mi->nz, &ModalIntegrals::modeZ);
    }
    auto tether = [&](const char* suffix, const char* unit, double TetherOutputs::*field) {
      add(n + suffix, unit, [field](const Row& r, int k) { return r.shared.tethers[k].*field; });
    };
    tether(".stretch_tip_m", "m", &TetherOutputs::stretch_tip);
    tether(".inplane_mid_m", "m", &TetherOutputs::inplane_mid);
    tether(".outplane_mid_m", "m", &TetherOutputs::outplane_mid);
    tether(".inplane_quarter_m", "m", &TetherOutputs::inplane_quarter);
    tether(".inplane_3quarter_m", "m", &TetherOutputs::inplane_3quarter);
    tether(".outplane_quarter_m", "m", &TetherOutputs::outplane_quarter);
    tether(".outplane_3quarter_m", "m", &TetherOutputs::outplane_3quarter);
    tether(".tension_base_n", "N", &TetherOutputs::tension_base);
    tether(".tension_tip_n", "N", &TetherOutputs::tension_tip);
    tether(".reel_force_n", "N", &TetherOutputs::reel_force);
    if (lm.tether.tension_only) tether(".end_push_n", "N", &TetherOutputs::end_push);  // (T 20a)
    if (!modes || mi->nx > 0) {  // (an inextensible tether has no strain)
      tether(".min_strain", "-", &TetherOutputs::min_strain);
      tether(".slack_fraction", "-", &TetherOutputs::slack_fraction);
    }
    add(n + ".slack", "0/1", [](const Row& r, int k) {
      return isSlack(r.model.links[k].tether, r.shared.tethers[k]) ? 1.0 : 0.0;
    });
    if (lm.tether.rateControlled())  // the reel's servo (theory.md 5.1)
      add(n + ".reel_rate_cmd_m_s", "m/s",
          [](const Row& r, int k) { return r.ws.data().links[k].tether.reel_command; });
    if (lm.tether.tensionControlled())  // the reel's brake force (theory.md 5.2)
      add(n + ".reel_force_cmd_n", "N",
          [](const Row& r, int k) { return r.ws.data().links[k].tether.reel_force_command; });
    if (lm.tether.reel.brake == ReelBrake::kCapstan)  // its wraps (theory.md 5.7)
      add(n + ".reel_wraps", "-",
          [](const Row& r, int k) { return r.ws.data().links[k].tether.reel_wraps; });
    if (lm.tether.reel.latches())  // stuck or slipping (theory.md 5.6)
      add(n + ".reel_stuck", "0/1",
          [](const Row& r, int k) { return r.model.links[k].tether.reel_stuck ? 1.0 : 0.0; });
    if (lm.tether.controlledReel()) {
      add(n + ".length_rate_m_s", "m/s",
          [](const Row& r, int k) { return r.ws.data().links[k].tether.ldot; });
      add(n + ".length_accel_m_s2", "m/s^2",
          [](const Row& r, int k) { return r.ws.data().links[k].tether.lddot; });
      tether(".reel_power_w", "W", &TetherOutputs::reel_power);
    }
    if (lm.feelsLorentz(model.environment)) {  // (theory.md 11.5)
      add(n + ".current_a", "A",
          [](const Row& r, int k) { return r.ws.data().links[k].environment.current; });
      add(n + ".emf_v", "V",
          [](const Row& r, int k) { return r.ws.data().links[k].environment.emf; });
      add(n + ".lorentz_force_n", "N", [](const Row& r, int k) {
        return r.ws.data().links[k].environment.lorentz_force.norm();
      });
      add(n + ".lorentz_power_w", "W",
          [](const Row& r, int k) { return r.ws.data().links[k].environment.lorentz_power; });
      if (lm.tether.current.law == CurrentLaw::kBare) {  // (theory.md 11.9)
        add(n + ".contactor_current_a", "A",
            [](const Row& r, int k) { return r.ws.data().links[k].environment.contactor_current; });
        add(n + ".bias_root_v", "V",
            [](const Row& r, int k) { return r.ws.data().links[k].environment.bias_root; });
        add(n + ".bias_tip_v", "V",
            [](const Row& r, int k) { return r.ws.data().links[k].environment.bias_tip; });
        add(n + ".saturated_length_m", "m",
            [](const Row& r, int k) { return r.ws.data().links[k].environment.saturated_length; });
      }
      if (lm.librationLimitedCurrent()) {  // (T 83, T 83a)
        add(n + ".current_scale", "-",
            [](const Row& r, int k) { return r.ws.data().links[k].tether.current_scale; });
        add(n + ".libration_amplitude_deg", "deg", [](const Row& r, int k) {
          return detail::librationAmplitude(libration(r.ws.link(k), r.ws.referenceOrbit()),
                                            r.model.orbit.meanMotion()) /
                 kDegToRad;
        });
      }
    }
  }
  if (lm.controlledOffset()) {  // the attachment's drive (theory.md 5.4), parent's body axes
    const char* cmd[] = {".offset_cmd_x_m", ".offset_cmd_y_m", ".offset_cmd_z_m"};
    const char* pos[] = {".offset_x_m", ".offset_y_m", ".offset_z_m"};
    for (int i = 0; i < 3; ++i) {
      add(n + cmd[i], "m",
          [i](const Row& r, int k) { return r.ws.data().links[k].offset_command_B[i]; });
      add(n + pos[i], "m", [i](const Row& r, int k) { return r.ws.data().links[k - 1].p_B[i]; });
    }
    add(n + ".offset_power_w", "W", [](const Row& r, int k) {
      const LinkCache& p = r.ws.data().links[k - 1];
      return r.ws.data().links[k].lambda.dot(p.T * p.pdot_B);  // the drive's power (T 29)
    });
  }
  if (slot > 0 || model.pinned()) {  // a joint at its root (0 once an event frees it: 7.4)
    const char* axes[] = {".joint_force_x_n", ".joint_force_y_n", ".joint_force_z_n"};
    for (int i = 0; i < 3; ++i)
      add(n + axes[i], "N", [i](const Row& r, int k) { return r.joint_force_L[k][i]; });
  }
}

void OutputTable::addSystemColumns() {
  add("energy_j", "J", [](const Row& r) { return r.shared.inv.energy(); });
  add("angmom_x", "kg m^2/s", [](const Row& r) { return r.H_eci.x(); });
  add("angmom_y", "kg m^2/s", [](const Row& r) { return r.H_eci.y(); });
  add("angmom_z", "kg m^2/s", [](const Row& r) { return r.H_eci.z(); });
  add("energy_rel_j", "J", [](const Row& r) { return r.shared.inv.energy_relative; });
  add("kinetic_rel_j", "J", [](const Row& r) { return r.shared.inv.kinetic_relative; });
  add("angmom_rel", "kg m^2/s",
      [](const Row& r) { return r.shared.inv.angular_momentum_relative.norm(); });
  add("energy_dev_j", "J", [](const Row& r) { return r.shared.inv.energy_deviation; });
  add("angmom_dev_x", "kg m^2/s", [](const Row& r) { return r.Hdev_eci.x(); });
  add("angmom_dev_y", "kg m^2/s", [](const Row& r) { return r.Hdev_eci.y(); });
  add("angmom_dev_z", "kg m^2/s", [](const Row& r) { return r.Hdev_eci.z(); });
  add("jacobi_dev_j", "J", [](const Row& r) {
    const double n = r.model.orbit.meanMotion();
    return r.shared.inv.energy_deviation - n * r.shared.inv.angular_momentum_deviation.z();
  });
  add("power_prescribed_w", "W",
      [](const Row& r) { return prescribedPower(r.model, r.ws, &r.shared.tethers); });
  add("dissipation_w", "W", [](const Row& r) { return r.shared.inv.dissipation; });
  add("mass_kg", "kg", [](const Row& r) { return r.shared.inv.mass; });
  add("orbit_radius_m", "m", [](const Row& r) { return r.shared.inv.r_cm.norm(); });
  add("true_anomaly_deg", "deg", [](const Row& r) {
    double nu =
        std::atan2(r.shared.inv.r_cm.y(), r.shared.inv.r_cm.x()) + r.model.orbit.trueAnomaly0();
    nu = std::fmod(nu, 2 * kPi);
    if (nu < 0) nu += 2 * kPi;
    return nu * kRadToDeg;
  });
}

// The columns of the part whose root is the planned link `slot` (theory.md 7.4): NAME.part_*,
// NaN while its root hangs from a tether or is not there yet (the first part's: the whole
// system's until a release).
void OutputTable::addPartColumns(const Model& model, int slot) {
  const int p = static_cast<int>(part_roots_.size());
  part_roots_.push_back(slot);
  const std::string n = planned_[slot] + ".part_";
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  auto part = [&](const char* name, const char* unit, std::function<double(const Row::Part&)> f) {
    add(n + name, unit, [p, f](const Row& r) { return r.parts[p].inv ? f(r.parts[p]) : kNaN; });
  };
  using P = const Row::Part&;
  part("mass_kg", "kg", [](P q) { return q.inv->mass; });
  part("energy_dev_j", "J", [](P q) { return q.inv->energy_deviation; });
  part("energy_rel_j", "J", [](P q) { return q.inv->energy_relative; });
  part("angmom_dev_x", "kg m^2/s", [](P q) { return q.H_dev_eci.x(); });
  part("angmom_dev_y", "kg m^2/s", [](P q) { return q.H_dev_eci.y(); });
  part("angmom_dev_z", "kg m^2/s", [](P q) { return q.H_dev_eci.z(); });
  part("orbit_radius_m", "m", [](P q) { return q.inv->r_cm.norm(); });
  part("semi_major_axis_m", "m", [](P q) { return q.elements.semi_major_axis; });
  part("eccentricity", "-", [](P q) { return q.elements.eccentricity; });
  part("perigee_radius_m", "m", [](P q) { return q.elements.perigeeRadius(); });
  part("apogee_radius_m", "m", [](P q) { return q.elements.apogeeRadius(); });
  part("inclination_deg", "deg", [](P q) { return q.elements.inclination * kRadToDeg; });
  if (!model.environment.enabled) return;
  part("cm_latitude_deg", "deg", [](P q) { return q.geodetic.latitude * kRadToDeg; });
  part("cm_longitude_deg", "deg", [](P q) { return q.geodetic.longitude * kRadToDeg; });
  part("cm_altitude_m", "m", [](P q) { return q.geodetic.altitude; });
}

// With an environment (theory.md 11.1): where the centre of mass is over the Earth, and its
// osculating orbit.
void OutputTable::addEnvironmentColumns() {
  add("power_environment_w", "W", [](const Row& r) { return environmentPower(r.ws); });
  add("cm_latitude_deg", "deg", [](const Row& r) { return r.cm_geodetic.latitude * kRadToDeg; });
  add("cm_longitude_deg", "deg", [](const Row& r) { return r.cm_geodetic.longitude * kRadToDeg; });
  add("cm_altitude_m", "m", [](const Row& r) { return r.cm_geodetic.altitude; });
  add("osc_semi_major_axis_m", "m", [](const Row& r) { return r.cm_elements.semi_major_axis; });
  add("osc_eccentricity", "-", [](const Row& r) { return r.cm_elements.eccentricity; });
  // An angle of the osculating or the mean orbit.
  using E = OrbitalElements;
  auto angle = [&](const char* name, E Row::*orbit, double E::*field) {
    add(name, "deg", [orbit, field](const Row& r) { return (r.*orbit).*field * kRadToDeg; });
  };
  angle("osc_inclination_deg", &Row::cm_elements, &E::inclination);
  angle("osc_raan_deg", &Row::cm_elements, &E::raan);
  angle("osc_arg_perigee_deg", &Row::cm_elements, &E::arg_perigee);
  // Its mean orbit: the short-period terms of J_2 removed (theory.md 11.8, T 84); the mean
  // altitude is the mean semi-major axis over the equatorial radius.
  add("mean_semi_major_axis_m", "m", [](const Row& r) { return r.cm_mean.semi_major_axis; });
  add("mean_altitude_m", "m",
      [](const Row& r) { return r.cm_mean.semi_major_axis - kEarthRadius; });
  add("mean_eccentricity", "-", [](const Row& r) { return r.cm_mean.eccentricity; });
  angle("mean_inclination_deg", &Row::cm_mean, &E::inclination);
  angle("mean_raan_deg", &Row::cm_mean, &E::raan);
  angle("mean_arg_perigee_deg", &Row::cm_mean, &E::arg_perigee);
}

OutputTable::OutputTable(const Model& model, const std::vector<EventSpec>& events) {
  add("time_s", "s", [](const Row& r) { return r.t; });
  add("orbits", "-", [](const Row& r) { return r.t / r.model.orbit.period(); });
  // The links the run may come to have (a cut within a tether adds its piece: theory.md 7.4).
  const std::vector<PlannedLink> planned = plannedLinks(model, events);
  for (const PlannedLink& p : planned) planned_.push_back(p.link.name);
  for (size_t s = 0; s < planned.size(); ++s)
    addLinkColumns(model, planned[s].link, static_cast<int>(s));
  addSystemColumns();
  if (model.environment.enabled) addEnvironmentColumns();
  // The parts the events' releases and cuts may split the system into, by their roots.
  if (std::none_of(planned.begin() + 1, planned.end(), [](const PlannedLink& p) { return p.root; }))
    return;
  for (size_t s = 0; s < planned.size(); ++s)
    if (s == 0 || planned[s].root) addPartColumns(model, static_cast<int>(s));
}

int OutputTable::index(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

void OutputTable::row(const Model& model, Workspace& ws, double t, const double* y,
                      std::vector<double>& out, OutputState* state) const {
  std::vector<double> ydot(model.stateSize());
  evaluateDerivative(model, ws, t, y, ydot.data());
  OutputState shared = outputState(model, ws, t, state);
  Row r{model, ws, t, shared, linkIndices(model, planned_), {}, {}, {}, {}, {}, {}, {}, {}};
  const int n = model.numLinks();
  r.yaw_deg.assign(n, 0.0);
  r.joint_force_L.resize(n);
  for (int k = 0; k < n; ++k) {
    const Mat3& L = shared.frameOf(k);  // (its part's)
    if (!model.links[k].isTether())
      r.yaw_deg[k] = angles321(L.transpose() * ws.data().links[k].T)[2] * kRadToDeg;
    r.joint_force_L[k] = L.transpose() * jointForce(model, ws, k);  // on this link
  }
  for (int slot : part_roots_) {
    Row::Part& p = r.parts.emplace_back();
    const int root = r.link[slot];
    if (root < 0 || model.links[root].parent >= 0) continue;  // (not separated yet)
    const auto it = std::find_if(shared.parts.begin(), shared.parts.end(),
                                 [&](const OutputState::Part& q) { return q.root == root; });
    p.inv = it == shared.parts.end() ? &shared.inv : &it->inv;  // (one part: the whole)
    p.H_dev_eci = model.eci_from_P * p.inv->angular_momentum_deviation;
    p.elements = elementsFromCartesian(model.orbit.mu(), model.eci_from_P * p.inv->r_cm,
                                       model.eci_from_P * p.inv->v_cm);
    if (model.environment.enabled) p.geodetic = detail::placeOf(model, t, p.inv->r_cm);
  }
  r.H_eci = model.eci_from_P * shared.inv.angular_momentum;
  r.Hdev_eci = model.eci_from_P * shared.inv.angular_momentum_deviation;
  if (model.environment.enabled) {
    r.cm_geodetic = detail::placeOf(model, t, shared.inv.r_cm);
    r.cm_elements = elementsFromCartesian(model.orbit.mu(), model.eci_from_P * shared.inv.r_cm,
                                          model.eci_from_P * shared.inv.v_cm);
    const EnvironmentModel& env = model.environment;
    r.cm_mean =
        meanFromOsculating(r.cm_elements, env.hasZonal() ? kEgm96J[2] : 0.0, env.zonal_radius);
  }
  out.clear();
  for (const Column& c : columns_) out.push_back(c.get(r));
  if (state) *state = std::move(shared);
}

}  // namespace tethys
