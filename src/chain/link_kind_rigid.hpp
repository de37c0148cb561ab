// A rigid body's parts of the chain's per-link steps (link_kinds.hpp; docs/theory.md 2.1),
// inline: the steps of the hot path call them once per link and evaluation.
#pragma once

#include "chain/link_kinds.hpp"
#include "compile/compile.hpp"
#include "environment/environment_forces.hpp"
#include "mechanics/links.hpp"

namespace tethys::detail {

inline void RigidKind::allocate(const LinkModel&, LinkCache&) {}

inline void RigidKind::positions(const Model& model, WorkspaceData& ws, int k, const double* y) {
  const LinkModel& lm = model.links[k];
  const LinkLayout& L = lm.layout;
  LinkCache& c = ws.links[k];
  const double t = ws.t;
  const double* q_wxyz = L.attitude.of(y);
  const Quat q(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
  c.T = q.normalized().toRotationMatrix();
  const RigidModel& rm = lm.rigid;
  const TetherModel* deployed =
      rm.deploys_tether >= 0 ? &model.links[rm.deploys_tether].tether : nullptr;
  c.deployed_length =
      deployed ? tetherLength(model.links[rm.deploys_tether], t, y, ws.side) : ProfileSample{};
  rigidMassProperties(rm, deployed, c.deployed_length, c);
  for (int j = 0; j < L.pulse_end.size; ++j) c.pulse_end[j] = L.pulse_end.of(y)[j];  // (T 80a)
  if (model.hasChild(k)) {
    // Attachment of the next link on this body, eq. (26) d_{k+1}(t), body axes.
    attachmentAt(model.links[k + 1], t, y, ws.side, c.p_B, c.pdot_B, c.pddot_presc_B);
  } else {
    c.p_B.setZero();
    c.pdot_B.setZero();
    c.pddot_presc_B.setZero();
  }
}

inline void RigidKind::velocities(const LinkModel&, const double* rates, LinkCache& c) {
  c.omega_B = Vec3(rates[0], rates[1], rates[2]);
}

inline void RigidKind::terms(const Model& model, WorkspaceData& ws, int k) {
  const LinkModel& lm = model.links[k];
  LinkCache& c = ws.links[k];
  rigidLinkTerms(model.orbit.mu(), c, ws.loads[k], c);
  if (lm.rigid.actuated()) {  // its thrusters and attitude hold (theory.md 5.8)
    c.h.head<3>() += c.actuation.force;
    c.h.segment<3>(3) += c.actuation.torque_B;
  }
  if (model.environment.enabled)  // the environment's forces (theory.md 11.3)
    c.environment = rigidEnvironment(model.environment, ws.environment, lm.rigid, c, c);
}

inline void RigidKind::coordinateRates(const LinkLayout& L, const LinkCache&, const double* y,
                                       double* ydot) {
  Eigen::Vector4d::Map(L.coordinates().of(ydot)) =
      quaternionRate(L.attitude.of(y), L.angular_rate.of(y));
}

}  // namespace tethys::detail
