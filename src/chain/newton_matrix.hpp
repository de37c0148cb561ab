// The implicit integrators' Newton matrix I - gamma J, approximated by its stiff part and solved
// at order-N cost with the chain's own joint-force sweep (docs/theory.md 14, T 58-T 60). Private
// to the library: the steppers use it as the preconditioner of their Krylov solver.
#pragma once

#include <vector>

#include "chain/workspace.hpp"
#include "mechanics/links.hpp"

namespace tethys::detail {

/// P = I - gamma J_s, J_s the Jacobian of the state derivative with the mass matrix, the link
/// kinematics and the elastic forces' derivatives (T 58) kept and every other force's
/// derivative dropped (T 59). P z = r is solved as (M + gamma^2 K + gamma C) z_v = M r_v -
/// gamma K r_q on the chain's velocities, then z_q = r_q + gamma E z_v (T 60), each in one
/// outward and one inward pass.
class NewtonMatrix {
 public:
  explicit NewtonMatrix(const Model& model);

  /// Takes the mass matrices, the joint maps B and the elastic Jacobians of an evaluation at the
  /// state the matrix is built at: ws must have just evaluated the derivative there.
  void capture(const Workspace& ws);
  /// Factors P for this gamma [s] from the captured terms. False if a link's M + gamma^2 K +
  /// gamma C or a joint's eliminated block is not positive definite.
  bool factor(double gamma);
  double gamma() const { return gamma_; }  // [s] of the last factor
  /// z = P^-1 r at the state y (for the quaternions' kinematics). All arrays of the state's size.
  void solve(const double* y, const double* r, double* z);
  /// [rad/s] The fastest frequency of the captured elastic modes: the square root of the largest
  /// eigenvalue of M^-1 K (T 61), by power iteration with the chain's sweep. 0 without modes.
  /// Leaves P factored for gamma = 0.
  double fastestElasticFrequency(int iterations = 60);

 private:
  /// The chain's sweep for the link forces links_[k].force: the solution of (M + gamma^2 K +
  /// gamma C) x = P^T f in factors_.data().links[k].vdot (link velocities).
  void sweep();
  /// A bead tether's part of the force M P r_v - gamma K r_q, and of K w in the power
  /// iteration: each segment's K (T 98) on the relative displacement of its two points.
  void addBeadStiffness(int k, const double* point_displacement, double scale, VecX& force) const;
  struct Link {
    MatX mass;                // the captured M (nv x nv; empty for a bead tether)
    VecX point_mass;          // a bead tether's M, its diagonal (T 92)
    ElasticJacobian elastic;  // a tether's K and C (nf x nf), empty for a rigid link
    std::vector<Mat3> bead_stiffness, bead_damping;  // a bead tether's, per segment (T 98)
    VecX displacement;     // its points' displacements in r (the exit's 0): nv scratch
    VecX velocity, force;  // nv scratch: P r_v, and M P r_v - gamma K r_q
  };
  const Model& model_;
  Workspace factors_;  // the chain sweep's factors of M + gamma^2 K + gamma C
  std::vector<Link> links_;
  double gamma_ = 0.0;
};

}  // namespace tethys::detail
