// Output quantities, computed only at output times (allocation allowed here).
#include "tethys/outputs.hpp"

#include <algorithm>
#include <cmath>

#include "../mechanics/gravity.hpp"
#include "../mechanics/links.hpp"
#include "tethys/orbit.hpp"

namespace tethys {

namespace {

// sum_rows int A_r B_r dxi for coefficient fields A, B (3 x nb).
double fieldDot(const ModalIntegrals& mi, const Mat3X& A, const Mat3X& B) {
  MatX3 GBt(mi.nb, 3);
  detail::gramProduct(mi.gram, B, GBt);
  return detail::fieldOuter(A, GBt).trace();
}

}  // namespace

Vec3 stowedVelocity(const Model& model, const Workspace& ws, int k) {
  const LinkCache& p = ws.links[k - 1];
  const RigidModel& deployer = model.links[k - 1].rigid;
  if (deployer.deploys_tether != k) return ws.links[k].Ddot;  // (no reel: never used)
  return p.Ddot + p.T * p.omega_B.cross(deployer.stow_point_B);
}

Vec3 jointForce(const Model& model, const Workspace& ws, int k) {
  const LinkCache& c = ws.links[k];
  if (!model.links[k].isTether() || c.tether.ldot == 0.0) return c.lambda;
  // The multiplier of a deploying tether's root also carries the momentum rho ldot v_s that the
  // deployer's Lagrangian gives the stowed tether it pays out (T 19).
  return c.lambda - model.links[k].tether.density * c.tether.ldot * stowedVelocity(model, ws, k);
}

TetherOutputs tetherOutputs(const Model& model, const Workspace& ws, int k) {
  const LinkModel& lm = model.links[k];
  const TetherModel& tm = lm.tether;
  const ModalIntegrals& mi = tm.modal();
  const LinkCache& c = ws.links[k];
  const TetherCache& tc = c.tether;
  const int nx = mi.nx, ny = mi.ny, nz = mi.nz;
  TetherOutputs o;
  for (int j = 0; j < nx; ++j) o.stretch_tip += shapeU(j, 1.0) * tc.delta[mi.modeX(j)];
  for (int j = 0; j < ny; ++j) o.inplane_mid += shapeV(j, 0.5) * tc.delta[mi.modeY(j)];
  for (int j = 0; j < nz; ++j) o.outplane_mid += shapeV(j, 0.5) * tc.delta[mi.modeZ(j)];
  const double* delta = tc.delta.data();
  o.strain_tension_base = tm.ea * detail::probeStrain(mi, delta, tc.l, 0);
  o.strain_tension_tip = tm.ea * detail::probeStrain(mi, delta, tc.l, mi.numProbes() - 1);
  o.min_strain = detail::minProbeStrain(mi, delta, tc.l, nullptr);
  // End forces from the joint forces (docs/theory.md 4.3, T 19-T 21): what load cells at the
  // deployer exit and at the tip body would read. Tangents at the ends, P axes.
  // s0 = T (i + Phi'(0) delta / l) and Rdot(0) = Ddot + ldot s0, the velocity of the material
  // entering at the root (also in the l equation below).
  const Vec3 s0 = c.T * detail::endTangent(mi, tc, 0);
  const Vec3 Rdot0 = c.Ddot + tc.ldot * s0;
  const Vec3 root_tangent = s0.normalized();
  const Vec3 tip_tangent = (c.T * detail::endTangent(mi, tc, 1)).normalized();
  o.tension_base = (tm.density * tc.ldot * Rdot0 - c.lambda).dot(root_tangent);
  o.reel_force = -jointForce(model, ws, k).dot(root_tangent);
  o.tension_tip = k + 1 < model.numLinks() ? -ws.links[k + 1].lambda.dot(tip_tangent)
                                           : ws.loads[k].force.dot(tip_tangent);

  // The l equation (l treated as a coordinate with a multiplier f_l), evaluated after the solve:
  //   f_l = d/dt dK/dldot - dK/dl + dV/dl - Q_l.
  const double rho = tm.density, l = tc.l, ld = tc.ldot, m = c.m;
  const Mat3& T = c.T;
  // s(xi) = i + (1 - xi) Phi' delta / l: d R / d l at a fixed material point.
  Mat3X Cs;
  detail::materialLengthField(mi, tc, Cs);
  // Material acceleration (body frame) with the solved accelerations.
  const Vec3 Dddot_B = T.transpose() * c.vdot.head<3>();
  const Vec3 wdot = tc.E * c.vdot.segment<2>(3) + tc.omegadot_bias_B;
  const Mat3 Wx = skew(c.omega_B);
  Mat3X Cacc = (skew(wdot) + Wx * Wx) * tc.Cg + 2.0 * Wx * tc.Cgd + tc.Cgdd;
  Cacc.col(ModalIntegrals::kOne) += Dddot_B;
  const double* deltaddot = c.vdot.data() + detail::kTetherModalVelocity;
  for (int j = 0; j < nx; ++j) Cacc(0, mi.u(j)) += deltaddot[mi.modeX(j)];
  for (int j = 0; j < ny; ++j) Cacc(1, mi.v(j)) += deltaddot[mi.modeY(j)];
  for (int j = 0; j < nz; ++j) Cacc(2, mi.v(j)) += deltaddot[mi.modeZ(j)];
  double fl =
      m * fieldDot(mi, Cacc, Cs) + rho * ld * Rdot0.dot(s0) - 0.5 * rho * Rdot0.squaredNorm();
  // Gravity: the label form dV_t/dl = rho v(root) + int rho grad v . T s dx.
  const double mu = model.orbit.mu();
  const detail::GravityField field = detail::pointMassField(mu, T.transpose() * c.D);
  Mat3X Cgrad = field.hessian * tc.Cg;
  Cgrad.col(ModalIntegrals::kOne) += field.gradient;
  fl += rho * field.potential + m * fieldDot(mi, Cgrad, Cs);
  // Strain energy: V_e = V2 + V3 + V4 with V_n of degree n in delta scaling as l^-(n-1).
  if (!tm.tension_only) {
    const Vec3 Ve = detail::tetherStrainEnergyParts(tm, tc);
    fl -= (Ve[0] + 2.0 * Ve[1] + 3.0 * Ve[2]) / l;
  } else {  // dV_e/dl at fixed delta of the quadrature form, by a central difference
    TetherCache probe = tc;
    const double h = 1e-6 * l;
    probe.l = l + h;
    const double Vp = detail::tetherStrainEnergy(tm, probe);
    probe.l = l - h;
    fl += (Vp - detail::tetherStrainEnergy(tm, probe)) / (2.0 * h);
  }
  // The deployer body loses the stowed point mass: -dK_p/dl + dV_p/dl.
  if (k > 0 && model.links[k - 1].rigid.deploys_tether == k) {
    const LinkCache& p = ws.links[k - 1];
    const Vec3& ps = model.links[k - 1].rigid.stow_point_B;
    const Vec3 vs = p.Ddot + p.T * p.omega_B.cross(ps);
    fl += 0.5 * rho * vs.squaredNorm();
    fl -= rho * detail::bodyGravity(mu, 1.0, ps, ps * ps.transpose(), p.T, p.D).potential;
  }
  // Loads and the joint force of the body at the tip (it acts at the tip, dR_tip/dl = T i).
  const LinkLoads& ld_ext = ws.loads[k];
  fl -= l * ld_ext.distributed.dot(T * (Cs * mi.mean)) + ld_ext.force.dot(T.col(0));
  if (k + 1 < model.numLinks()) fl += ws.links[k + 1].lambda.dot(T.col(0));
  o.length_force = fl;
  o.reel_power = fl * ld;
  return o;
}

bool isSlack(const TetherModel& tm, const TetherOutputs& o) {
  // An inextensible tether (no longitudinal mode) has no strain: its tension is the constraint
  // force, slack when it would push.
  if (tm.modal().nx == 0) return !(o.tension_base > 0.0 && o.tension_tip > 0.0);
  return o.min_strain <= 0.0;
}

double prescribedPower(const Model& model, const Workspace& ws) {
  double P = 0.0;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkCache& c = ws.links[k];
    if (model.links[k].isTether()) P += tetherOutputs(model, ws, k).reel_power;
    if (k > 0 && !model.links[k - 1].isTether()) {
      const LinkCache& p = ws.links[k - 1];
      P += c.lambda.dot(p.T * p.pdot_B);  // offset drive: joint force times relative velocity
    }
  }
  return P;
}

Mat3 localOrbitalFrame(const Model& model, const Workspace& ws, const Invariants& inv) {
  Vec3 r = inv.r_cm, v = inv.v_cm;
  if (model.pinned()) {
    r = ws.orbit_state.r;
    v = ws.orbit_state.v;
  }
  Mat3 L;
  L.col(0) = r.normalized();
  L.col(2) = r.cross(v).normalized();
  L.col(1) = L.col(2).cross(L.col(0));
  return L;
}

OutputTable::OutputTable(const Model& model) {
  auto& c = columns_;
  c = {"time_s", "orbits"};
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const std::string& n = lm.name;
    c.push_back(n + ".pitch_deg");
    c.push_back(n + ".roll_deg");
    if (!lm.isTether()) {
      c.push_back(n + ".yaw_deg");
    } else {
      const ModalIntegrals& mi = lm.tether.modal();
      c.push_back(n + ".length_m");
      for (int j = 0; j < mi.nx; ++j) c.push_back(n + ".long" + std::to_string(j + 1) + "_m");
      for (int j = 0; j < mi.ny; ++j) c.push_back(n + ".inplane" + std::to_string(j + 1) + "_m");
      for (int j = 0; j < mi.nz; ++j) c.push_back(n + ".outplane" + std::to_string(j + 1) + "_m");
      for (const char* s : {".stretch_tip_m", ".inplane_mid_m", ".outplane_mid_m",
                            ".tension_base_n", ".tension_tip_n", ".reel_force_n", ".slack"})
        c.push_back(n + s);
    }
    if (!lm.layout.hasRootState())  // a joint at its root
      for (const char* s : {".joint_force_x_n", ".joint_force_y_n", ".joint_force_z_n"})
        c.push_back(n + s);
  }
  for (const char* s : {"energy_j", "angmom_x", "angmom_y", "angmom_z", "energy_rel_j",
                        "kinetic_rel_j", "angmom_rel", "energy_dev_j", "angmom_dev_x",
                        "angmom_dev_y", "angmom_dev_z", "jacobi_dev_j", "power_prescribed_w",
                        "dissipation_w", "mass_kg", "orbit_radius_m", "true_anomaly_deg"})
    c.push_back(s);
}

int OutputTable::index(const std::string& name) const {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  return it == columns_.end() ? -1 : static_cast<int>(it - columns_.begin());
}

void OutputTable::row(const Model& model, Workspace& ws, double t, const double* y,
                      std::vector<double>& out) const {
  std::vector<double> ydot(model.stateSize());
  evaluateDerivative(model, ws, t, y, ydot.data());
  const Invariants inv = computeInvariants(model, ws);
  const Mat3 L = localOrbitalFrame(model, ws, inv);
  out.clear();
  out.push_back(t);
  out.push_back(t / model.orbit.period());
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkCache& c = ws.links[k];
    const Vec3 ang = angles321(L.transpose() * c.T) * kRadToDeg;
    out.push_back(ang[0]);
    out.push_back(ang[1]);
    if (!lm.isTether()) {
      out.push_back(ang[2]);
    } else {
      const TetherOutputs to = tetherOutputs(model, ws, k);
      out.push_back(c.tether.l);
      for (int i = 0; i < lm.tether.modal().nf(); ++i) out.push_back(c.tether.delta[i]);
      out.push_back(to.stretch_tip);
      out.push_back(to.inplane_mid);
      out.push_back(to.outplane_mid);
      out.push_back(to.tension_base);
      out.push_back(to.tension_tip);
      out.push_back(to.reel_force);
      out.push_back(isSlack(lm.tether, to) ? 1.0 : 0.0);
    }
    if (!lm.layout.hasRootState()) {                            // a joint at its root
      const Vec3 f = L.transpose() * jointForce(model, ws, k);  // on this link, orbital axes
      out.push_back(f.x());
      out.push_back(f.y());
      out.push_back(f.z());
    }
  }
  const Vec3 H_eci = model.eci_from_P * inv.angular_momentum;
  const double n = model.orbit.meanMotion();
  out.push_back(inv.energy());
  out.push_back(H_eci.x());
  out.push_back(H_eci.y());
  out.push_back(H_eci.z());
  out.push_back(inv.energy_relative);
  out.push_back(inv.kinetic_relative);
  out.push_back(inv.angular_momentum_relative.norm());
  const Vec3 Hdev_eci = model.eci_from_P * inv.angular_momentum_deviation;
  out.push_back(inv.energy_deviation);
  out.push_back(Hdev_eci.x());
  out.push_back(Hdev_eci.y());
  out.push_back(Hdev_eci.z());
  out.push_back(inv.energy_deviation - n * inv.angular_momentum_deviation.z());
  out.push_back(prescribedPower(model, ws));
  out.push_back(inv.dissipation);
  out.push_back(inv.mass);
  out.push_back(inv.r_cm.norm());
  double nu = std::atan2(inv.r_cm.y(), inv.r_cm.x()) + model.orbit.trueAnomaly0();
  nu = std::fmod(nu, 2 * kPi);
  if (nu < 0) nu += 2 * kPi;
  out.push_back(nu * kRadToDeg);
}

}  // namespace tethys
