// The state-derivative pipeline (order N), in named stages:
//   computePositions -> computeVelocities -> computeLinkTerms -> solveChain
// Each stage reads the Model (const) and the stages before it in the Workspace, and writes its
// own cache. Nothing here allocates after the Workspace is constructed.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Cholesky>

#include "tethys/model.hpp"
#include "tethys/small_cholesky.hpp"

namespace tethys {

/// Loads applied by user code (controllers, disturbances), all in the simulation frame P.
struct LinkLoads {
  Vec3 force = Vec3::Zero();        // [N] rigid: force at point_B; tether: at the tip
  Vec3 point_B = Vec3::Zero();      // [m] rigid: point of application, body axes
  Vec3 torque_B = Vec3::Zero();     // [N m] rigid: torque, body axes
  Vec3 distributed = Vec3::Zero();  // [N/m] tether: uniform force per unit length
  void clear() { *this = LinkLoads(); }
};

struct Workspace;
/// Called inside every state-derivative evaluation after positions and velocities are known
/// (read them from the workspace); writes loads. Must not allocate if the hot path is to stay
/// allocation free.
using LoadFunction =
    std::function<void(double t, const Model&, const Workspace&, std::vector<LinkLoads>&)>;

/// Position-dependent fields of a tether (body frame), as coefficients over the modal basis.
struct TetherCache {
  double l = 0, ldot = 0, lddot = 0;     // [m], [m/s], [m/s^2]
  double alpha = 0, beta = 0;            // [rad] pitch and roll of the tether frame in P
  double alphadot = 0, betadot = 0;      // [rad/s]
  Eigen::Matrix<double, 3, 2> E;         // omega_B = E (alphadot, betadot)
  Vec3 omegadot_bias_B;                  // Edot thetadot
  VecX delta, deltadot;                  // modal coordinates [m], rates [m/s]
  Mat3X Cg, Cgd, Cgdd, Cf;               // 3 x nb: g, gdot, gddot bias, force per unit mass
  MatX3 GCgT, GCfT;                      // nb x 3: G Cg^T, G Cf^T
  VecX fmodal;                           // nf: generalized forces on delta
  VecX strain_grad, damping_force;       // nf
  VecX work_t1, work_t2, work_t3;        // nt scratch
  VecX work_t4;                          // nt scratch
  MatX work_tt1, work_tt2;               // nt x nt scratch
  VecX q_a, q_b, q_c, q_ad, q_bd, q_cd;  // nq scratch (tension-only model)
};

struct LinkCache {
  // position stage
  Mat3 T = Mat3::Identity();  // body -> P
  Vec3 D = Vec3::Zero();      // [m] frame origin in P
  Vec3 D_rel = Vec3::Zero();  // [m] D minus the reference orbit position (kept to full precision)
  Vec3 p_B = Vec3::Zero();    // [m] attachment point of the next joint, this link's frame
  Vec3 pdot_B = Vec3::Zero(), pddot_presc_B = Vec3::Zero();
  double m = 0;      // [kg] mass at t
  double mdot = 0;   // [kg/s]
  Vec3 S_B, Sdot_B;  // [kg m] first moment about the origin
  Mat3 J_B, Jdot_B;  // [kg m^2] inertia about the origin
  Mat3 Pi_B;         // [kg m^2] second moment int r r^T dm about the origin
  // velocity stage
  Vec3 Ddot = Vec3::Zero();      // [m/s] in P
  Vec3 Ddot_rel = Vec3::Zero();  // [m/s] Ddot minus the reference orbit velocity
  Vec3 omega_B = Vec3::Zero();   // [rad/s] body axes
  VecX v;                        // link velocity, Ddot first
  // link terms
  MatX M;  // nv x nv
  Eigen::LLT<MatX> llt;
  VecX h;                     // generalized forces minus velocity terms
  Mat3X B;                    // 3 x nv: velocity of the next joint's attachment point
  Vec3 gamma = Vec3::Zero();  // acceleration bias of the joint at this link's root
  // solve
  /// nv x 8, row-major: M^-1 [A^T, B^T, h, 0] = [Y, Z, u, 0] (the zero column pads the rows to
  /// whole vector registers).
  Eigen::Matrix<double, Eigen::Dynamic, 8, Eigen::RowMajor> solved;
  Mat3 BZ;                        // B M^-1 B^T
  Vec3 Bu = Vec3::Zero();         // B M^-1 h
  Mat3 off;                       // block-tridiagonal system: coupling of joints k and k + 1
  SmallCholesky<3> schur_factor;  // its eliminated diagonal block
  Vec3 rhs = Vec3::Zero();
  Vec3 lambda = Vec3::Zero();  // [N] force of joint at the root on this link, P frame
  VecX vdot;
  TetherCache tether;
};

struct Workspace {
  /// loads: the user's load function, called in every evaluation (optional).
  explicit Workspace(const Model& model, LoadFunction loads = {});
  std::vector<LinkCache> links;
  std::vector<LinkLoads> loads;
  LoadFunction load_function;
  // Set by every evaluation from its arguments (read by the stages after computePositions):
  double t = 0.0;                          // [s]
  ProfileSide side = ProfileSide::kAfter;  // the prescribed profiles' side at t (profile.hpp)
  OrbitState orbit_state;                  // the reference orbit at t
};

/// `side` picks the one-sided limit of the prescribed lengths and offsets where t is one of
/// their breakpoints (Model::breakpoints()); elsewhere it changes nothing.
void computePositions(const Model& model, Workspace& ws, double t, const double* y,
                      ProfileSide side = ProfileSide::kAfter);
void computeVelocities(const Model& model, Workspace& ws, const double* y);
void computeLinkTerms(const Model& model, Workspace& ws);
void solveChain(const Model& model, Workspace& ws);

/// The whole pipeline: y -> ydot (side as for computePositions). Returns false if the state is
/// not finite.
bool evaluateDerivative(const Model& model, Workspace& ws, double t, const double* y, double* ydot,
                        ProfileSide side = ProfileSide::kAfter);

}  // namespace tethys
