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
    link.mass = MatX::Zero(nv, nv);
    link.velocity = VecX::Zero(nv);
    link.force = VecX::Zero(nv);
    if (lm.kind == LinkKind::kTether) link.elastic = ElasticJacobian(lm.tether.modal());
    LinkCache& f = factors_.data().links[k];
    f.h.setZero();
    f.extra_rhs.setZero();
  }
}

void NewtonMatrix::capture(const Workspace& ws) {
  for (int k = 0; k < model_.numLinks(); ++k) {
    const LinkModel& lm = model_.links[k];
    const LinkCache& c = ws.data().links[k];
    Link& link = links_[k];
    link.mass = c.M;
    factors_.data().links[k].B = c.B;
    if (lm.kind == LinkKind::kTether && lm.tether.modal().nf() > 0)
      tetherElasticJacobian(lm.tether, c.tether.delta, c.tether.l, link.elastic);
  }
}

bool NewtonMatrix::factor(double gamma) {
  gamma_ = gamma;
  bool definite = true;
  for (int k = 0; k < model_.numLinks(); ++k) {
    Link& link = links_[k];
    LinkCache& f = factors_.data().links[k];
    f.M = link.mass;
    const int nf = static_cast<int>(link.elastic.stiffness.rows());
    if (nf > 0)  // T 60: the elastic forces' derivatives join the modal block of M
      f.M.bottomRightCorner(nf, nf) +=
          gamma * gamma * link.elastic.stiffness + gamma * link.elastic.damping;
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
    link.force.noalias() = link.mass * link.velocity;
    const int nf = static_cast<int>(link.elastic.stiffness.rows());
    if (nf > 0)
      link.force.tail(nf).noalias() -=
          g * link.elastic.stiffness * Eigen::Map<const VecX>(L.modal.of(r), nf);
  }
  sweep();
  // The velocities' solution, then the positions' (z_q = r_q + g E z_v).
  for (int k = n - 1; k >= 0; --k) {
    const LinkModel& lm = model_.links[k];
    const LinkLayout& L = lm.layout;
    const VecX& dv = factors_.data().links[k].vdot;
    const StateSlice rates = L.rates();
    for (int i = 0; i < rates.size; ++i) rates.of(z)[i] = dv[3 + i];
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
  // Power iteration on the modal block of M^-1 K (its other rows do not feed back: K acts on
  // the modal coordinates only), from every modal coordinate at 1.
  double norm = 0.0, lambda = 0.0;
  for (Link& link : links_)
    if (link.elastic.stiffness.rows() > 0) {
      link.velocity.setZero();
      link.velocity.tail(link.elastic.stiffness.rows()).setOnes();
      norm += link.elastic.stiffness.rows();
    }
  if (norm == 0.0) return 0.0;
  norm = std::sqrt(norm);
  for (int it = 0; it < iterations; ++it) {
    for (Link& link : links_) {
      link.force.setZero();
      const int nf = static_cast<int>(link.elastic.stiffness.rows());
      if (nf > 0)
        link.force.tail(nf).noalias() = link.elastic.stiffness * link.velocity.tail(nf) / norm;
    }
    sweep();
    double next = 0.0;
    for (int k = 0; k < model_.numLinks(); ++k) {
      Link& link = links_[k];
      const int nf = static_cast<int>(link.elastic.stiffness.rows());
      if (nf == 0) continue;
      link.velocity.tail(nf) = factors_.data().links[k].vdot.tail(nf);
      next += link.velocity.tail(nf).squaredNorm();
    }
    lambda = std::sqrt(next);  // |M^-1 K w| for |w| = 1
    norm = lambda;
    if (!(norm > 0.0)) return 0.0;
  }
  return std::sqrt(lambda);
}

}  // namespace tethys::detail
