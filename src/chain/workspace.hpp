// The solver's per-link cache (private to the library): a link's kinematics, tether fields and
// terms (mechanics/link_state.hpp) with the joint-force solve's own scratch (chain_solve.cpp).
#pragma once

#include <array>

#include "chain/small_cholesky.hpp"
#include "environment/environment_forces.hpp"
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

struct LinkCache : LinkKinematics, LinkTerms, JointSolve {
  TetherCache tether;
  ActuatorLimits limits;
  Vec3 offset_command_B = Vec3::Zero();  // [m] a controlled attachment's d_cmd (parent's axes)
  ProfileSample deployed_length;         // a deployer: its tether's length sample (positions)
  LinkEnvironment environment;           // what the environment's forces left (theory.md 11.3)
};

}  // namespace detail

using detail::LinkCache;
using detail::TetherCache;

}  // namespace tethys
