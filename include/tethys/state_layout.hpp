// Where each link's coordinates sit in the state vector (docs/theory.md 1).
//
// y = [all positions; all velocities; actuator states]. Each link owns one contiguous run of
// positions and one of velocities; within them its coordinates have names (in the spirit of
// MuJoCo's *_adr/*_num and Pinocchio's idx_q/nq). Everything that reads or writes the state goes
// through these slices, so a new state (a controlled reel length, an offset) is one change in
// compile's layout step.
#pragma once

namespace tethys {

/// A contiguous range of the state vector: indices [start, start + size), absolute in y.
struct StateSlice {
  int start = 0;
  int size = 0;
  bool empty() const { return size == 0; }
  int end() const { return start + size; }
  double* of(double* y) const { return y + start; }
  const double* of(const double* y) const { return y + start; }
};

/// The reference orbit (docs/theory.md 11.6) of a free first link or of a perturbed pinned one,
/// after the actuators: the osculating orbit it was last re-based on, and what the re-basings
/// moved from the deviations of the energy and the angular momentum into the reference. A part
/// an event made has its own (theory.md 7.4), without the offsets. Constant between re-basings
/// (a zero derivative).
struct ReferenceLayout {
  StateSlice position, velocity;       // [m], [m/s] r and v at the epoch, P axes (3 each)
  StateSlice epoch;                    // [s] t0 (1)
  StateSlice energy_offset;            // [J] M (eps_ref - eps_ref(0)) (1)
  StateSlice angular_momentum_offset;  // [kg m^2/s] M (h_ref - h_ref(0)), P axes (3)
  bool present() const { return !position.empty(); }
  int size() const {
    return position.size + velocity.size + epoch.size + energy_offset.size +
           angular_momentum_offset.size;
  }
};

struct LinkLayout {
  /// Link 0 of a free chain, and the root of a part an event freed (theory.md 7.4) (Encke's
  /// form): its origin's deviation from its part's reference orbit, D - r_ref(t) [m] and
  /// Ddot - v_ref(t) [m/s], P axes (the model's reference for link 0, part_reference for the
  /// others). Empty for every other link (their origin follows from the parent's: eqs. 26 and
  /// 34).
  StateSlice root_position, root_velocity;
  /// Rigid: the quaternion (w, x, y, z) of body -> P. Tether: pitch and roll (alpha, beta) [rad]
  /// of the tether frame in its chart, T = C Rz(alpha) Ry(beta) (docs/theory.md 3.6).
  StateSlice attitude;
  /// Rigid: omega in body axes [rad/s]. Tether: (alphadot, betadot) [rad/s].
  StateSlice angular_rate;
  /// Tether: the modal coordinates delta [m] (longitudinal, then in-plane, then out-of-plane;
  /// ModalIntegrals::modeX/Y/Z index them) and their rates [m/s]. Empty for a rigid link.
  StateSlice modal, modal_rate;
  /// A bead tether (theory.md 15): its beads' positions relative to its origin D, r_j - D [m],
  /// and their velocities relative to Ddot, u_j - Ddot [m/s], bead by bead from the root (3
  /// each, P axes). Empty for every other link.
  StateSlice bead_offset, bead_velocity;
  /// The link's whole runs (the slices above, in this order).
  StateSlice positions, velocities;
  /// A tether whose reel is controlled (rate or tension mode): its length l [m] and rate ldot
  /// [m/s], in the actuator block that follows all velocities. Empty for every other link.
  StateSlice reel_length, reel_rate;
  /// A reel whose tracking law integrates its error (TrackingLaw::integral_gain, T 78a): chi =
  /// int (l - l_ref) dt [m s], in the actuator block after ldot. Empty for every other link.
  StateSlice reel_integral;
  /// A reel whose law is sampled (ReelLawSpec::sample_period, T 78b): the command held since the
  /// last sample (a rate [m/s], a force [N] or a capstan's wraps), constant between samples.
  StateSlice reel_held;
  /// A reel whose actuator lags (ReelSpec::actuator_lag, T 78c): the command it applies (a rate
  /// [m/s], a force [N] or a capstan's wraps), following the law's. Empty for every other link.
  StateSlice reel_lagged;
  /// A body with on/off thrusters (ThrusterSpec::pulse_period, T 80a): each one's pulse end [s]
  /// (the time its present pulse ends), in thruster order, constant between its samples.
  StateSlice pulse_end;
  /// A link whose attachment on its parent is controlled: the offset d [m] and its rate [m/s]
  /// (3 each, the parent's body axes), in the actuator block. Empty for every other link.
  StateSlice offset, offset_rate;
  /// A tether: its chart C (theory.md 3.6) as a rotation vector [rad] (axis times angle, P
  /// axes; 0 is P), constant between the run's changes of chart, in the chart block at the end
  /// of the state. Empty for a rigid link.
  StateSlice chart;
  /// The root of a part an event made (k > 0, theory.md 7.4): its own reference orbit (r, v and
  /// the epoch; no offsets), which its root's deviation counts from, after the model's
  /// reference block. Empty for link 0 (the model's reference is the first part's) and for every
  /// link that hangs from another.
  ReferenceLayout part_reference;
  /// Size of the link velocity v = (Ddot, rates): 6 (rigid), 5 + nf (tether) or 3 + 3 N (a
  /// tether of N beads).
  int nv = 0;
  /// The structure the passes read, from the links' parents (layOutState): the next link
  /// hangs from this one; this link's joint is coupled with its parent's in the joints' sweep
  /// (both exist, theory.md 4.2 and 7.4).
  bool has_child = false;
  bool coupled_to_parent = false;

  bool hasRootState() const { return !root_position.empty(); }
  /// The link velocity's entries held in the state are v[firstStateVelocity() .. nv): Ddot is a
  /// state only for a free first link.
  int firstStateVelocity() const { return hasRootState() ? 0 : 3; }
  /// The link's own coordinates (attitude, then modal, then beads) and their rates, contiguous.
  StateSlice coordinates() const {
    return {attitude.start, attitude.size + modal.size + bead_offset.size};
  }
  StateSlice rates() const {
    return {angular_rate.start, angular_rate.size + modal_rate.size + bead_velocity.size};
  }
};

/// The orbit a pinned first link follows when the environment perturbs it (docs/theory.md 11.7):
/// its root's deviation from the reference orbit, D_0 - r_ref(t) [m] and Ddot_0 - v_ref(t)
/// [m/s], P axes, integrated under the same environment as the bodies (T 63). After the actuator
/// block; empty for a free first link and for a pinned one on the Kepler orbit.
struct PinnedOrbitLayout {
  StateSlice position, velocity;
  bool present() const { return !position.empty(); }
  int size() const { return position.size + velocity.size; }
};

}  // namespace tethys
