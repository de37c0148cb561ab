// The Newton matrix of the implicit integrators at order-N cost (docs/theory.md 14): the stiff
// part of the Jacobian (T 58, T 59) solved by the chain's joint-force sweep (T 60).
#include "chain/newton_matrix.hpp"

#include <algorithm>
#include <cmath>

#include "chain/passes.hpp"

namespace tethys::detail {

NewtonMatrix::NewtonMatrix(const Model& model)
    : model_(model), factors_(model), links_(model.links.size()) {
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    Link& link = links_[k];
    const int nv = lm.nv();
    link.mass = MatX::Zero(lm.isBeads() ? 0 : nv, lm.isBeads() ? 0 : nv);  // (beads: diagonal)
    link.velocity = VecX::Zero(nv);
    link.force = VecX::Zero(nv);
    if (lm.kind == LinkKind::kTether) link.elastic = ElasticJacobian(lm.tether.modal());
    LinkCache& f = factors_.data().links[k];
    f.h.setZero();
    f.extra_rhs.setZero();
    if (lm.isBeads()) {  // (its M + gamma^2 K + gamma C by blocks, T 99)
      link.bead_stiffness.assign(lm.tether.beads, Mat3::Zero());
      link.bead_damping.assign(lm.tether.beads, Mat3::Zero());
      link.displacement = VecX::Zero(nv);
      link.point_mass = VecX::Zero(nv);
      f.point_coupled = true;
    }
  }
}

void NewtonMatrix::capture(const Workspace& ws) {
  for (int k = 0; k < model_.numLinks(); ++k) {
    const LinkModel& lm = model_.links[k];
    const LinkCache& c = ws.data().links[k];
    Link& link = links_[k];
    if (lm.isBeads())  // (its M is diagonal, T 92: O(N) to keep and to apply)
      link.point_mass = c.M.diagonal();
    else
      link.mass = c.M;
    factors_.data().links[k].B = c.B;
    if (lm.kind == LinkKind::kTether && lm.tether.modal().nf() > 0)
      tetherElasticJacobian(lm.tether, c.tether.delta, c.tether.l, link.elastic);
    if (lm.isBeads())
      beadSegmentJacobians(lm.tether, c.beads.l, c.beads.segments, link.bead_stiffness,
                           link.bead_damping);
  }
}

void NewtonMatrix::addBeadStiffness(int k, const double* point_displacement, double scale,
                                    VecX& force) const {
  const Link& link = links_[k];
  for (int j = 0; j < static_cast<int>(link.bead_stiffness.size()); ++j) {
    // Segment j + 1 joins points j and j + 1 (force rows 3 j and 3 (j + 1)).
    const Vec3 stretch =
        Vec3::Map(point_displacement + 3 * (j + 1)) - Vec3::Map(point_displacement + 3 * j);
    const Vec3 pull = scale * (link.bead_stiffness[j] * stretch);
    force.segment<3>(3 * j) += pull;
    force.segment<3>(3 * (j + 1)) -= pull;
  }
}

bool NewtonMatrix::factor(double gamma) {
  gamma_ = gamma;
  bool definite = true;
  for (int k = 0; k < model_.numLinks(); ++k) {
    Link& link = links_[k];
    LinkCache& f = factors_.data().links[k];
    if (link.bead_stiffness.empty()) f.M = link.mass;  // (a bead link's: point_diag below)
    const int nf = static_cast<int>(link.elastic.stiffness.rows());
    if (nf > 0)  // T 60: the elastic forces' derivatives join the modal block of M
      f.M.bottomRightCorner(nf, nf) +=
          gamma * gamma * link.elastic.stiffness + gamma * link.elastic.damping;
    if (!link.bead_stiffness.empty()) {  // T 99: each segment's blocks join its two points'
      const int n = static_cast<int>(link.bead_stiffness.size());
      for (int j = 0; j <= n; ++j) f.point_diag[j] = link.point_mass[3 * j] * Mat3::Identity();
      for (int j = 0; j < n; ++j) {
        const Mat3 block = gamma * gamma * link.bead_stiffness[j] + gamma * link.bead_damping[j];
        f.point_diag[j] += block;
        f.point_diag[j + 1] += block;
        f.point_off[j] = -block;
      }
    }
    f.gamma.setZero();  // the sweep solves for velocities: no acceleration bias
    definite = eliminateJoint(model_, factors_.data(), k) && definite;
  }
  return definite;
}

void NewtonMatrix::sweep() {
  const int n = model_.numLinks();
  for (int k = 0; k < n; ++k) {
    LinkCache& f = factors_.data().links[k];
    f.h = links_[k].force;
    solveLinkForce(f);
    eliminateJointRhs(model_, factors_.data(), k);
  }
  for (int k = n - 1; k >= 0; --k) substituteJoint(model_, factors_.data(), k, true);
}

void NewtonMatrix::solve(const double* y, const double* r, double* z) {
  const int n = model_.numLinks();
  const double g = gamma_;
  std::copy(r, r + model_.stateSize(), z);  // the entries P leaves as they are (T 60)
  // The chain's link velocities of r's velocities (eq. 34, its part linear in the rates), and
  // their momenta M P r_v less gamma K r_q.
  for (int k = 0; k < n; ++k) {
    const LinkLayout& L = model_.links[k].layout;
    Link& link = links_[k];
    const int parent = model_.links[k].parent;
    if (parent < 0)
      link.velocity.head<3>() =
          L.hasRootState() ? Vec3(Vec3::Map(L.root_velocity.of(r))) : Vec3::Zero();
    else
      link.velocity.head<3>().noalias() = factors_.data().links[parent].B * links_[parent].velocity;
    const StateSlice rates = L.rates();
    link.velocity.tail(rates.size) = Eigen::Map<const VecX>(rates.of(r), rates.size);
    if (model_.links[k].isBeads())  // (v holds the beads' Ddot + w_j: T 92)
      for (int i = 3; i < link.velocity.size(); ++i) link.velocity[i] += link.velocity[i % 3];
    if (model_.links[k].isBeads())
      link.force = link.point_mass.cwiseProduct(link.velocity);
    else
      link.force.noalias() = link.mass * link.velocity;
    const int nf = static_cast<int>(link.elastic.stiffness.rows());
    if (nf > 0)
      link.force.tail(nf).noalias() -=
          g * link.elastic.stiffness * Eigen::Map<const VecX>(L.modal.of(r), nf);
    if (!link.bead_stiffness.empty()) {  // the springs see the beads' offsets from the exit
      link.displacement.tail(L.bead_offset.size) =  // (the exit's: 0, T 99)
          Eigen::Map<const VecX>(L.bead_offset.of(r), L.bead_offset.size);
      addBeadStiffness(k, link.displacement.data(), g, link.force);  // (-g K r_q)
    }
  }
  sweep();
  // The velocities' solution, then the positions' (z_q = r_q + g E z_v).
  for (int k = n - 1; k >= 0; --k) {
    const LinkModel& lm = model_.links[k];
    const LinkLayout& L = lm.layout;
    const VecX& dv = factors_.data().links[k].vdot;
    const StateSlice rates = L.rates();
    for (int i = 0; i < rates.size; ++i) rates.of(z)[i] = dv[3 + i];
    if (lm.isBeads())  // (the state's w_j = u_j - Ddot)
      for (int i = 0; i < rates.size; ++i) rates.of(z)[i] -= dv[i % 3];
    if (L.hasRootState())
      for (int i = 0; i < 3; ++i) {
        L.root_velocity.of(z)[i] = dv[i];
        L.root_position.of(z)[i] += g * dv[i];
      }
    double* zq = L.coordinates().of(z);
    const double* zv = rates.of(z);
    if (lm.isTether()) {
      for (int i = 0; i < rates.size; ++i) zq[i] += g * zv[i];
    } else {
      Eigen::Vector4d::Map(zq) += g * quaternionRate(L.attitude.of(y), zv);
    }
    // The actuator states: l' = ldot and d' = ddot, their rates' equations left out of P.
    if (!L.reel_length.empty()) *L.reel_length.of(z) += g * *L.reel_rate.of(z);
    for (int i = 0; i < L.offset.size; ++i) L.offset.of(z)[i] += g * L.offset_rate.of(z)[i];
  }
  // A perturbed pinned orbit's deviation: r' = v, its rate's equation left out of P (T 63).
  const PinnedOrbitLayout& pin = model_.pinned_orbit;
  for (int i = 0; i < pin.position.size; ++i) pin.position.of(z)[i] += g * pin.velocity.of(z)[i];
}

double NewtonMatrix::fastestElasticFrequency(int iterations) {
  factor(0.0);
  // Power iteration on M^-1 K restricted to the rows K acts on (a tether's modal coordinates, a
  // bead tether's points: the other rows do not feed back), from every one of them at 1.
  auto elasticRows = [&](int k) {
    return model_.links[k].isBeads() ? static_cast<int>(links_[k].velocity.size())
                                     : static_cast<int>(links_[k].elastic.stiffness.rows());
  };
  double norm = 0.0, lambda = 0.0;
  for (int k = 0; k < model_.numLinks(); ++k) {
    const int rows = elasticRows(k);
    links_[k].velocity.setZero();
    links_[k].velocity.tail(rows).setOnes();
    if (model_.links[k].isBeads())  // (a common translation stretches nothing)
      for (int i = 0; i < rows; ++i) links_[k].velocity[i] = (i / 3) % 2 == 0 ? 1.0 : -1.0;
    norm += rows;
  }
  if (norm == 0.0) return 0.0;
  norm = std::sqrt(norm);
  for (int it = 0; it < iterations; ++it) {
    for (int k = 0; k < model_.numLinks(); ++k) {
      Link& link = links_[k];
      link.force.setZero();
      const int nf = static_cast<int>(link.elastic.stiffness.rows());
      if (nf > 0)
        link.force.tail(nf).noalias() = link.elastic.stiffness * link.velocity.tail(nf) / norm;
      if (!link.bead_stiffness.empty())  // K w, the springs' elastic force's opposite (T 98)
        addBeadStiffness(k, link.velocity.data(), -1.0 / norm, link.force);
    }
    sweep();
    double next = 0.0;
    for (int k = 0; k < model_.numLinks(); ++k) {
      Link& link = links_[k];
      const int rows = elasticRows(k);
      if (rows == 0) continue;
      link.velocity.tail(rows) = factors_.data().links[k].vdot.tail(rows);
      next += link.velocity.tail(rows).squaredNorm();
    }
    lambda = std::sqrt(next);  // |M^-1 K w| for |w| = 1
    norm = lambda;
    if (!(norm > 0.0)) return 0.0;
  }
  return std::sqrt(lambda);
}

}  // namespace tethys::detail
