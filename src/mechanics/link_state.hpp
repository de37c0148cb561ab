// The per-link state of one evaluation (private to the library): what the kinematics give a
// link, the tether's fields over the modal basis, and the link's terms of eqs. (10)-(21), in the
// decoupled form that the chain solve consumes (docs/theory.md 2, 4.2).
#pragma once

#include "mechanics/link_beads.hpp"
#include "tethys/types.hpp"

namespace tethys::detail {

/// Mass properties at t about the link's origin, body axes.
struct MassProperties {
  double m = 0;                                    // [kg] mass at t
  double mdot = 0;                                 // [kg/s]
  Vec3 S_B = Vec3::Zero(), Sdot_B = Vec3::Zero();  // [kg m] first moment
  Mat3 J_B = Mat3::Zero(), Jdot_B = Mat3::Zero();  // [kg m^2] inertia
  Mat3 Pi_B = Mat3::Zero();                        // [kg m^2] second moment int r r^T dm
};

/// Position and velocity stages of one link.
struct LinkKinematics : MassProperties {
  Mat3 T = Mat3::Identity();  // body -> P
  Vec3 D = Vec3::Zero();      // [m] frame origin in P
  Vec3 D_rel = Vec3::Zero();  // [m] D minus the reference orbit position (kept to full precision)
  Vec3 p_B = Vec3::Zero();    // [m] attachment point of the next joint, this link's frame
  Vec3 pdot_B = Vec3::Zero(), pddot_presc_B = Vec3::Zero();
  Vec3 Ddot = Vec3::Zero();      // [m/s] in P
  Vec3 Ddot_rel = Vec3::Zero();  // [m/s] Ddot minus the reference orbit velocity
  Vec3 omega_B = Vec3::Zero();   // [rad/s] body axes
  VecX v;                        // link velocity, Ddot first
};

/// Scratch of the l equation (T 15, length_equation.cpp), which outputs and the tension-mode
/// reel solve evaluate after the chain solve: not part of the state of an evaluation.
struct LengthScratch {
  Mat3X Cs, Cacc;   // 3 x nb: s = dR/dl at a material point, acceleration minus force
  MatX3 GBt;        // nb x 3
  VecX t1, t2, q;   // nt
  VecX x;           // nx
  VecX qa, qb, qc;  // nq (tension-only model)
};

/// Position-dependent fields of a tether (body frame), as coefficients over the modal basis.
struct TetherCache {
  double l = 0, ldot = 0, lddot = 0;  // [m], [m/s], [m/s^2]
  double reel_command = 0;            // [m/s] a rate-controlled reel's ldot_cmd after clipping
  double reel_force_command = 0;      // [N] a tension-controlled reel's force after clipping
  double reel_wraps = 0;              // [-] a capstan brake's wraps after clipping (T 77)
  double current_command = 0;         // [A] a profile-law tether's current (theory.md 11.5)
  double current_scale = 1;           // [-] its libration limit's factor s (T 83)
  double reel_integral = 0;           // [m s] a tracking law's chi = int e dt (T 78a)
  double reel_integral_rate = 0;      // [m] chi' (e, or 0 while the reel holds or is clipped)
  double reel_held = 0;               // a sampled law's held command (T 78b)
  double reel_lagged = 0;             // the command a lagging actuator applies (T 78c)
  double reel_lag_rate = 0;           // its rate, (clip(command) - applied) / tau_a
  double alpha = 0, beta = 0;         // [rad] pitch and roll of the tether frame in its chart
  Vec3 chart_key = Vec3::Zero();      // the chart's rotation vector that `chart` was made from
  Mat3 chart = Mat3::Identity();      // C (theory.md 3.6, T 64)
  double alphadot = 0, betadot = 0;   // [rad/s]
  Eigen::Matrix<double, 3, 2> E;      // omega_B = E (alphadot, betadot)
  Vec3 omegadot_bias_B;               // Edot thetadot
  VecX delta, deltadot;               // modal coordinates [m], rates [m/s]
  Mat3X Cg, Cgd, Cgdd, Cf;            // 3 x nb: g, gdot, gddot bias, force per unit mass
  double force_field_lddot = 0;       // [m/s^2] the lddot that Cf was built with
  Vec3 strain_energy_by_degree;       // [J] V_2, V_3, V_4 of the taut model (eq. 19)
  MatX3 GCgT;                         // nb x 3: G Cg^T
  MatX3 GCfT;   // nb x 3: G Cf^T on the rows of g's coefficients (B_xi, U_j, V_j) only
  VecX fmodal;  // nf: generalized forces on delta
  VecX strain_grad, damping_force;       // nf
  VecX work_t1, work_t2, work_t3;        // nt scratch
  VecX work_t4;                          // nt scratch
  MatX work_tt1, work_tt2;               // nt x nt scratch
  VecX q_a, q_b, q_c, q_ad, q_bd, q_cd;  // nq scratch (tension-only model)
  mutable LengthScratch length_scratch;  // (read-only evaluations of the l equation use it)
};

/// A bead tether's state at an evaluation (theory.md 15): its length, masses, the beads relative
/// to the exit and its segments.
struct BeadCache {
  double l = 0;  // [m]
  BeadMasses masses;
  Mat3X offset, rel_velocity;  // 3 x N: s_j = r_j - D [m], w_j = u_j - Ddot [m/s], P axes
  BeadSegments segments;
};

/// The decoupled link's equations M vdot = h (+ joint forces through A and B), eq. (13).
struct LinkTerms {
  MatX M;   // nv x nv mass matrix
  VecX h;   // generalized forces minus velocity terms
  Mat3X B;  // 3 x nv: velocity of the next joint's attachment point, B v
};

}  // namespace tethys::detail
