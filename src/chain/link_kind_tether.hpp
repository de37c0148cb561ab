// A tether's parts of the chain's per-link steps (link_kinds.hpp; docs/theory.md 2.2),
// inline: the steps of the hot path call them once per link and evaluation.
#pragma once

#include <new>

#include "chain/link_kinds.hpp"
#include "compile/compile.hpp"
#include "environment/environment_forces.hpp"
#include "mechanics/links.hpp"
#include "mechanics/tether_chart.hpp"

namespace tethys::detail {

inline void TetherKind::allocate(const LinkModel& lm, LinkCache& c) {
  const ModalIntegrals& mi = lm.tether.modal();
  TetherCache& tc = c.tether;
  const int nf = mi.nf(), nb = mi.nb, nt = mi.nt;
  tc.delta = VecX::Zero(nf);
  tc.deltadot = VecX::Zero(nf);
  tc.Cg = Mat3X::Zero(3, nb);
  tc.Cgd = Mat3X::Zero(3, nb);
  tc.Cgdd = Mat3X::Zero(3, nb);
  tc.Cf = Mat3X::Zero(3, nb);
  tc.GCgT = MatX3::Zero(nb, 3);
  tc.GCfT = MatX3::Zero(nb, 3);
  tc.fmodal = VecX::Zero(nf);
  tc.strain_grad = VecX::Zero(nf);
  tc.damping_force = VecX::Zero(nf);
  tc.work_t1 = VecX::Zero(nt);
  tc.work_t2 = VecX::Zero(nt);
  tc.work_t3 = VecX::Zero(nt);
  tc.work_t4 = VecX::Zero(nt);
  tc.work_tt1 = MatX::Zero(nt, nt);
  tc.work_tt2 = MatX::Zero(nt, nt);
  const int nq = static_cast<int>(mi.quad_weight.size());
  // Quadrature scratch only where it is used, so that the data an evaluation touches stays
  // close together in memory.
  if (lm.tether.tension_only)
    for (VecX* v : {&tc.q_a, &tc.q_b, &tc.q_c, &tc.q_ad, &tc.q_bd, &tc.q_cd}) *v = VecX::Zero(nq);
  tc.E.setZero();
  tc.omegadot_bias_B.setZero();
  LengthScratch& ls = tc.length_scratch;
  for (Mat3X* f : {&ls.Cs, &ls.Cacc}) *f = Mat3X::Zero(3, nb);
  ls.GBt = MatX3::Zero(nb, 3);
  for (VecX* v : {&ls.t1, &ls.t2, &ls.q}) *v = VecX::Zero(nt);
  ls.x = VecX::Zero(mi.nx);
  for (VecX* v : {&ls.qa, &ls.qb, &ls.qc}) *v = VecX::Zero(nq);
}

inline void TetherKind::positions(const Model& model, WorkspaceData& ws, int k, const double* y) {
  const LinkModel& lm = model.links[k];
  LinkCache& c = ws.links[k];
  // A tether's deployer is the link before it (attachDeployers), which sampled the length in
  // this pass already.
  const bool deployed = k > 0 && model.links[k - 1].rigid.deploys_tether == k;
  const ProfileSample ls =
      deployed ? ws.links[k - 1].deployed_length : tetherLength(lm, ws.t, y, ws.side);
  c.tether.l = ls.value;
  c.tether.ldot = ls.rate;
  c.tether.lddot = ls.accel;
  c.tether.reel_integral = lm.layout.reel_integral.empty() ? 0.0 : *lm.layout.reel_integral.of(y);
  c.tether.reel_held = lm.layout.reel_held.empty() ? 0.0 : *lm.layout.reel_held.of(y);
  c.tether.reel_lagged = lm.layout.reel_lagged.empty() ? 0.0 : *lm.layout.reel_lagged.of(y);
  tetherPositionFields(lm.tether, lm.layout.coordinates().of(y), c, c.tether);
  // Its chart (T 64), made again only when the state's chart changes.
  TetherCache& tc = c.tether;
  const Vec3 chart(lm.layout.chart.of(y));
  if (!(chart == tc.chart_key)) {
    tc.chart_key = chart;
    tc.chart = chartRotation(chart.data());
  }
  if (!chart.isZero(0.0)) c.T = tc.chart * c.T;  // (P itself: nothing to apply)
}

inline void TetherKind::velocities(const LinkModel& lm, const double* rates, LinkCache& c) {
  tetherVelocityFields(lm.tether, rates, c, c.tether);
}

inline void TetherKind::terms(const Model& model, WorkspaceData& ws, int k) {
  const LinkModel& lm = model.links[k];
  LinkCache& c = ws.links[k];
  tetherLinkTerms(lm.tether, model.orbit.mu(), c, c.tether, ws.loads[k], c);
  // A tension reel's lddot is solved after the chain (theory.md 5.2): its h per unit lddot
  // rides along as the link solve's extra right-hand side.
  if (lm.tether.solvesLength())
    tetherLengthColumn(lm.tether.modal(), c, c.tether, 1.0, c.extra_rhs.data());
  // A profile's current, when no control pass set it (theory.md 11.5).
  if (lm.commandableCurrent() && !ws.has_actuators)
    c.tether.current_command = lm.tether.current.current(ws.t, ws.side).value;
  if (model.environment.enabled)  // the environment's forces (theory.md 11.3)
    c.environment = tetherEnvironment(model.environment, ws.environment, lm.tether, c, c.tether,
                                      c.field_index >= 0 ? &ws.fields[c.field_index] : nullptr, c);
}

inline void TetherKind::coordinateRates(const LinkLayout& L, const LinkCache&, const double* y,
                                        double* ydot) {
  const StateSlice rates = L.rates();
  const double* r = rates.of(y);
  double* pd = L.coordinates().of(ydot);
  for (int i = 0; i < rates.size; ++i) pd[i] = r[i];
  double* chart_rate = L.chart.of(ydot);  // constant between changes of chart
  for (int i = 0; i < L.chart.size; ++i) chart_rate[i] = 0.0;
}

inline void TetherKind::view(const LinkCache& c, LinkView& v) {
  const TetherCache& tc = c.tether;
  v.length = tc.l;
  v.length_rate = tc.ldot;
  v.length_accel = tc.lddot;
  v.reel_command = tc.reel_command;
  v.reel_force_command = tc.reel_force_command;
  new (&v.modal) Eigen::Map<const VecX>(tc.delta.data(), tc.delta.size());
  new (&v.modal_rate) Eigen::Map<const VecX>(tc.deltadot.data(), tc.deltadot.size());
}

}  // namespace tethys::detail
