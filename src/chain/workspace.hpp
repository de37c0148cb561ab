// The solver's per-link cache (private to the library): a link's kinematics, tether fields and
// terms (mechanics/link_state.hpp) with the joint-force solve's own scratch (chain_solve.cpp).
#pragma once

#include <Eigen/LU>
#include <array>
#include <vector>

#include "chain/small_cholesky.hpp"
#include "environment/environment_forces.hpp"
#include "mechanics/body_actuators.hpp"
#include "mechanics/link_state.hpp"
#include "tethys/dynamics.hpp"

namespace tethys {
namespace detail {

/// The joint-force solve of link k (eqs. 49-52) and the joint at its root.
struct JointSolve {
  Vec3 gamma = Vec3::Zero();  // acceleration bias of the joint at this link's root
  // The link's solve (docs/theory.md 4.2, T 14a-b), nq = nv - 3: M = [m I, C; C^T, M_qq] and
  // S = M_qq - C^T C / m = L L^T.
  VecX link_factor;     // L, nq x nq in the layout of cholesky:: (small_cholesky.hpp)
  MatX schur_scratch;   // S, for the sizes without a fixed-size solve (empty otherwise)
  Mat3X C_over_m;       // C / m (3 x nq)
  double inv_mass = 0;  // 1 / m
  /// A link whose M is diagonal in 3 x 3 blocks (a bead tether, T 95: its BeadCache's masses),
  /// with none of the factors above.
  bool diagonal_mass = false;
  /// Such a link in the Newton matrix (T 99): M + gamma^2 K + gamma C, block-tridiagonal in its
  /// points, by its diagonal and upper blocks (N + 1 and N), and their block Thomas factors: each
  /// eliminated pivot's Cholesky factor and S_{j-1}^-1 O_{j-1}.
  bool point_coupled = false;
  std::vector<Mat3> point_diag, point_off;
  std::vector<SmallCholesky<3>> point_pivot;
  std::vector<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> point_gain;
  /// nq x 8, row-major: L^-1 (R_2 - C^T R_1 / m) for the eight right-hand sides
  /// R = [A^T, B^T, h, e] (T 14b; 8 fill the rows to whole vector registers).
  Eigen::Matrix<double, Eigen::Dynamic, 8, Eigen::RowMajor> forward;
  Eigen::Matrix<double, 3, 2> rhs_top = Eigen::Matrix<double, 3, 2>::Zero();  // R_1 of h and e
  Vec3 Au = Vec3::Zero();                                                     // A M^-1 h
  Mat3 BZ = Mat3::Zero();                                                     // B M^-1 B^T
  Vec3 Bu = Vec3::Zero();                                                     // B M^-1 h
  Mat3 off = Mat3::Zero();  // block-tridiagonal system: coupling of joints k and k + 1
  /// S_{k-1}^-1 off_{k-1}: how the eliminated joint k - 1 enters joint k
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> coupling = Eigen::Matrix3d::Zero();
  SmallCholesky<3> schur_factor;  // its eliminated diagonal block
  Vec3 rhs = Vec3::Zero();
  Vec3 lambda = Vec3::Zero();  // [N] force of joint at the root on this link, P frame
  VecX vdot;                   // link accelerations
  /// e, the right-hand side solved with M alongside [A^T, B^T, h] (in the padding column): a
  /// tension-controlled reel's h per unit lddot (tetherLengthColumn), zero for other links.
  VecX extra_rhs;
  // A model with m tension-controlled reels: the chain's response to each reel's unit lddot.
  MatX vdot_response;                // nv x m
  Mat3X lambda_response;             // 3 x m
  Vec3 response_rhs = Vec3::Zero();  // the response's joint right-hand side (forward sweep)
};

/// Which limits of a link's actuators clip their commands at the last evaluation: -1 at the
/// lower, +1 at the upper, 0 within (the linearization keeps its steps inside, theory.md 12.3).
struct ActuatorLimits {
  signed char reel_rate = 0, reel_accel = 0, reel_force = 0;                  // a controlled reel's
  std::array<signed char, 3> offset_stroke{}, offset_rate{}, offset_accel{};  // a drive's
  bool operator==(const ActuatorLimits&) const = default;
};
/// x clipped to [lo, hi]; side is set to -1 if x < lo, +1 if x > hi, else 0, and to 0 also when
/// lo == hi (an axis held fixed, whose output does not depend on x: no kink).
inline double clip(double x, double lo, double hi, signed char& side) {
  side = lo == hi ? 0 : x < lo ? -1 : x > hi ? 1 : 0;
  return x < lo ? lo : x > hi ? hi : x;
}

/// An orbit given by a reference block of the state (r, v, epoch: theory.md 11.6), cached by
/// the block's values.
using ReferenceKey = std::array<double, 7>;  // r [m], v [m/s] (P axes), epoch [s]
struct ReferenceCache {
  KeplerOrbit orbit;
  ReferenceKey key{};
};

/// A separated part's reference orbit at t (theory.md 7.4): its state, and its position and
/// velocity relative to the orbit the chain's positions count from (WorkspaceData::orbit_state),
/// which its root's D_rel adds to the root's deviation.
struct PartReference {
  ReferenceCache cache;
  OrbitState state;
  Vec3 offset_position = Vec3::Zero(), offset_velocity = Vec3::Zero();  // [m], [m/s], P axes
};

struct LinkCache : LinkKinematics, LinkTerms, JointSolve {
  TetherCache tether;
  BeadCache beads;
  ActuatorLimits limits;
  Vec3 offset_command_B = Vec3::Zero();  // [m] a controlled attachment's d_cmd (parent's axes)
  ProfileSample deployed_length;         // a deployer: its tether's length sample (positions)
  LinkEnvironment environment;           // what the environment's forces left (theory.md 11.3)
  BodyActuation actuation;               // a body's thrusters and attitude hold (theory.md 5.8)
  PartReference part_reference;          // the root of a separated part: its own reference
  int field_index = -1;  // a tether with a current: its TetherField in WorkspaceData::fields
  std::array<double, limits::kMaxThrusters> pulse_end{};  // [s] its on/off thrusters' (T 80a)
};

/// The pipeline's caches (Workspace::data()): what the stages write and read, for one Model.
struct WorkspaceData {
  const Model* model = nullptr;  // the model the caches are laid out for
  std::vector<LinkCache> links;
  std::vector<LinkLoads> loads;
  std::vector<ActuatorCommand> commands;  // per link, as of the last evaluation
  std::vector<TetherField> fields;        // the current-carrying tethers' fields (velocity pass)
  bool has_actuators = false;      // the model has a controlled reel, attachment or actuated body
  std::vector<int> tension_reels;  // the links whose reel is under tension control
  // The tension-mode solve (theory.md 5.2): the l equations' f_l at lddot = 0, and the linear
  // system in the reels' accelerations.
  VecX reel_force0;              // m [N]
  MatX reel_matrix;              // m x m
  VecX reel_rhs, reel_solution;  // m: right-hand side, then the reels' lddot [m/s^2]
  Eigen::PartialPivLU<MatX> reel_lu;
  int bad_command_link = -1;  // the link whose command was not finite in the last evaluation
  // Set by every evaluation from its arguments (read by the stages after computePositions):
  double t = 0.0;                          // [s]
  ProfileSide side = ProfileSide::kAfter;  // the prescribed profiles' side at t (profile.hpp)
  /// The orbit the chain's positions count from at t: the reference orbit (a free first link),
  /// or the pinned first link's root on its orbit (theory.md 11.7; its acceleration is complete
  /// once link 0's terms are computed).
  OrbitState orbit_state;
  OrbitState reference_state;      // the reference Kepler orbit at t (the Encke deviations' origin)
  EnvironmentInstant environment;  // the environment at t (with an environment)
  // A free first link's re-based reference orbit (theory.md 11.6), cached by the state's block
  // that defines it, and the block's offsets as of the last evaluation.
  ReferenceCache reference;
  double reference_energy_offset = 0.0;                   // [J]
  Vec3 reference_angular_momentum_offset = Vec3::Zero();  // [kg m^2/s], P axes
};

}  // namespace detail

using detail::LinkCache;
using detail::TetherCache;

}  // namespace tethys
