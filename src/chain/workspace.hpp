// The solver's per-link cache (private to the library): a link's kinematics, tether fields and
// terms (mechanics/link_state.hpp) with the joint-force solve's own scratch (chain_solve.cpp).
#pragma once

#include <Eigen/Cholesky>

#include "../environment/environment_forces.hpp"
#include "../mechanics/link_state.hpp"
#include "small_cholesky.hpp"

namespace tethys {
namespace detail {

/// The joint-force solve of link k (eqs. 49-52) and the joint at its root.
struct JointSolve {
  Vec3 gamma = Vec3::Zero();  // acceleration bias of the joint at this link's root
  Eigen::LLT<MatX> llt;       // M's factor (link sizes without a fixed-size solver)
  /// nv x 8, row-major: M^-1 [A^T, B^T, h, 0] = [Y, Z, u, 0] (the zero column pads the rows to
  /// whole vector registers).
  Eigen::Matrix<double, Eigen::Dynamic, 8, Eigen::RowMajor> solved;
  Mat3 BZ = Mat3::Zero();   // B M^-1 B^T
  Vec3 Bu = Vec3::Zero();   // B M^-1 h
  Mat3 off = Mat3::Zero();  // block-tridiagonal system: coupling of joints k and k + 1
  /// S_{k-1}^-1 off_{k-1}: how the eliminated joint k - 1 enters joint k
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> coupling = Eigen::Matrix3d::Zero();
  SmallCholesky<3> schur_factor;  // its eliminated diagonal block
  Vec3 rhs = Vec3::Zero();
  Vec3 lambda = Vec3::Zero();  // [N] force of joint at the root on this link, P frame
  VecX vdot;                   // link accelerations
  /// The right-hand side solved with M alongside [A^T, B^T, h] (in the padding column): a
  /// tension-controlled reel's h per unit lddot (tetherLengthColumn), zero for other links.
  VecX extra_rhs;
  // A model with m tension-controlled reels: the chain's response to each reel's unit lddot.
  MatX vdot_response;                // nv x m
  Mat3X lambda_response;             // 3 x m
  Vec3 response_rhs = Vec3::Zero();  // the response's joint right-hand side (forward sweep)
};

struct LinkCache : LinkKinematics, LinkTerms, JointSolve {
  TetherCache tether;
  Vec3 offset_command_B = Vec3::Zero();  // [m] a controlled attachment's d_cmd (parent's axes)
  ProfileSample deployed_length;         // a deployer: its tether's length sample (positions)
  LinkEnvironment environment;           // what the environment's forces left (theory.md 11.3)
};

}  // namespace detail

using detail::LinkCache;
using detail::TetherCache;

}  // namespace tethys
