// The order-N pipeline: kinematics and link terms of each link, and the state derivative as one
// outward and one inward pass over the chain (passes.hpp). Links are free bodies; the chain
// enters only through the joint forces lambda_k (chain_solve.cpp; docs/theory.md 4.2).
#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

#include "chain/link_kinds.hpp"
#include "chain/passes.hpp"
#include "chain/workspace.hpp"
#include "mechanics/links.hpp"
#include "tethys/dynamics.hpp"

namespace tethys {

Workspace::Workspace(const Model& model, LoadFunction load_fn, ControlFunction control_fn)
    : data_(std::make_unique<detail::WorkspaceData>()),
      load_function_(std::move(load_fn)),
      control_function_(std::move(control_fn)) {
  detail::WorkspaceData& d = *data_;
  d.model = &model;
  d.links.resize(model.links.size());
  d.loads.resize(model.links.size());
  d.commands.resize(model.links.size());
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    if (!lm.controlledReel()) continue;
    d.has_actuators = true;
    if (lm.tether.solvesLength()) d.tension_reels.push_back(k);
  }
  // A profile's current goes through the control pass only if a control law may replace it.
  for (const LinkModel& lm : model.links)
    if (lm.controlledOffset() || lm.actuatedBody() || lm.librationLimitedCurrent() ||
        (control_function_ && lm.commandableCurrent()))
      d.has_actuators = true;
  const int m = static_cast<int>(d.tension_reels.size());
  if (m > 0) {
    d.reel_force0 = VecX::Zero(m);
    d.reel_matrix = MatX::Zero(m, m);
    d.reel_rhs = VecX::Zero(m);
    d.reel_solution = VecX::Zero(m);
    d.reel_lu = Eigen::PartialPivLU<MatX>(m);
  }
  for (size_t k = 0; k < model.links.size(); ++k) {
    const LinkModel& lm = model.links[k];
    LinkCache& c = d.links[k];
    const int nv = lm.nv();
    c.v = VecX::Zero(nv);
    c.M = MatX::Zero(nv, nv);
    c.h = VecX::Zero(nv);
    c.B = Mat3X::Zero(3, nv);
    const int nq = lm.isBeads() ? 0 : nv - 3;  // the link solve's sizes (chain_solve.cpp; a
    c.link_factor = VecX::Zero(nq * nq);       // bead tether's M is diagonal: none, T 95)
    if (!detail::hasFixedSizeSolver(nv) && nq > 0) c.schur_scratch = MatX::Zero(nq, nq);
    c.C_over_m = Mat3X::Zero(3, nq);
    c.forward.setZero(nq, 8);
    c.BZ.setZero();
    c.vdot = VecX::Zero(nv);
    c.extra_rhs = VecX::Zero(nv);
    if (m > 0) {
      c.vdot_response = MatX::Zero(nv, m);
      c.lambda_response = Mat3X::Zero(3, m);
    }
    const Mat3 identity = Mat3::Identity();
    c.schur_factor.factor(identity.data());  // defined contents from the start
    detail::forKind<detail::ChainKind>(lm.kind, [&](auto kind) { kind.allocate(lm, c); });
    if (lm.feelsLorentz(model.environment)) {
      c.field_index = static_cast<int>(d.fields.size());
      d.fields.emplace_back();
    }
  }
}

Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

double Workspace::time() const {
  return data_->t;
}
const OrbitState& Workspace::referenceOrbit() const {
  return data_->orbit_state;
}
const Model& Workspace::model() const {
  return *data_->model;
}

LinkView Workspace::link(int k) const {
  const LinkCache& c = data_->links.at(k);
  LinkView v;
  v.model = &data_->model->links[k];
  v.attitude = c.T;
  v.origin = c.D;
  v.origin_rel = c.D_rel;
  v.velocity = c.Ddot;
  v.velocity_rel = c.Ddot_rel;
  v.angular_velocity_B = c.omega_B;
  v.mass = c.m;
  v.offset_command_B = c.offset_command_B;
  if (c.field_index >= 0) {
    v.emf = data_->fields[c.field_index].emf;
    v.magnetic_field_P = data_->fields[c.field_index].mean_B_P;
  }
  detail::forKind<detail::ChainKind>(v.model->kind, [&](auto kind) { kind.view(c, v); });
  return v;
}

LinkView Workspace::link(std::string_view name) const {
  const Model& m = model();
  for (int k = 0; k < m.numLinks(); ++k)
    if (m.links[k].name == name) return link(k);
  throw std::out_of_range("no link named '" + std::string(name) + "'");
}

double LinkView::strainTensionAt(double xi) const {
  if (!model || !model->isTether()) return 0.0;
  const TetherModel& tm = model->tether;
  const ModalIntegrals& mi = tm.modal();
  double a = 0.0, b = 0.0, c = 0.0;  // the slope Phi'(xi) delta
  for (int j = 0; j < mi.nx; ++j) a += shapeUd(j, xi) * modal[mi.modeX(j)];
  for (int j = 0; j < mi.ny; ++j) b += shapeVd(j, xi) * modal[mi.modeY(j)];
  for (int j = 0; j < mi.nz; ++j) c += shapeVd(j, xi) * modal[mi.modeZ(j)];
  return tm.ea * detail::axialStrain(a, b, c, length);
}

namespace detail {

namespace {

// [m/s^2] The point mass's gravity at r (P axes), as KeplerOrbit::at forms it.
Vec3 pointMassAcceleration(double mu, const Vec3& r) {
  const double rn = r.norm();
  return -mu / (rn * rn * rn) * r;
}

}  // namespace

void beginEvaluation(const Model& model, Workspace& ws, double t, ProfileSide side,
                     const double* y) {
  // The caches are laid out for one Model: another one's state would be read with the wrong
  // slices (a copy of the Model is another one: make its own Workspace).
  if (ws.data().model != &model)
    throw std::invalid_argument(
        "the Workspace was made for another Model (make one with Workspace(model))");
  WorkspaceData& d = ws.data();
  d.t = t;
  d.side = side;
  // The reference Kepler orbit: the pinned link follows it; a free first link is integrated as
  // its deviation from it (Encke), so that rounding in a 7000 km position does not accumulate.
  d.reference_state = referenceStateAt(model, d, t, y);
  d.orbit_state = d.reference_state;
  const PinnedOrbitLayout& pin = model.pinned_orbit;
  if (pin.present()) {  // a perturbed pinned link's root, by its deviation (theory.md 11.7)
    d.orbit_state.r += Vec3::Map(pin.position.of(y));
    d.orbit_state.v += Vec3::Map(pin.velocity.of(y));
    d.orbit_state.a = pointMassAcceleration(model.orbit.mu(), d.orbit_state.r);
  }
  partReferencesAt(model, d, t, y);  // (after orbit_state: the parts' offsets from it)
  if (model.reference.present()) {
    d.reference_energy_offset = *model.reference.energy_offset.of(y);
    d.reference_angular_momentum_offset = Vec3::Map(model.reference.angular_momentum_offset.of(y));
  }
  if (model.environment.enabled)
    d.environment = environmentAt(model.environment, model.eci_from_P, t);
}

void linkPositions(const Model& model, WorkspaceData& ws, int k, const double* y) {
  const LinkModel& lm = model.links[k];
  const LinkLayout& L = lm.layout;
  LinkCache& c = ws.links[k];
  // Positions are chained relative to the reference orbit (no 7000 km terms in the sums).
  if (lm.parent < 0) {
    c.D_rel = L.hasRootState() ? Vec3(Vec3::Map(L.root_position.of(y))) : Vec3::Zero();
    // (a separated part's root counts from its own reference: theory.md 7.4)
    if (L.part_reference.present()) c.D_rel += c.part_reference.offset_position;
  } else {
    const LinkCache& parent = ws.links[lm.parent];
    c.D_rel.noalias() = parent.D_rel + parent.T * parent.p_B;  // eq. (26)
  }
  c.D = ws.orbit_state.r + c.D_rel;
  forKind<ChainKind>(lm.kind, [&](auto kind) { kind.positions(model, ws, k, y); });
}

void linkVelocities(const Model& model, WorkspaceData& ws, int k, const double* y) {
  const LinkModel& lm = model.links[k];
  const LinkLayout& L = lm.layout;
  LinkCache& c = ws.links[k];
  if (lm.parent < 0) {
    c.Ddot_rel = L.hasRootState() ? Vec3(Vec3::Map(L.root_velocity.of(y))) : Vec3::Zero();
    if (L.part_reference.present()) c.Ddot_rel += c.part_reference.offset_velocity;
  } else {
    // Eq. (34): velocity of the joint = velocity of the parent's attachment point.
    const LinkCache& parent = ws.links[lm.parent];
    c.Ddot_rel.noalias() =
        parent.Ddot_rel + parent.T * (parent.omega_B.cross(parent.p_B) + parent.pdot_B);
  }
  c.Ddot = ws.orbit_state.v + c.Ddot_rel;
  c.v.head<3>() = c.Ddot;
  const StateSlice rates = L.rates();
  const double* r = rates.of(y);
  for (int i = 0; i < rates.size; ++i) c.v[3 + i] = r[i];
  forKind<ChainKind>(lm.kind, [&](auto kind) { kind.velocities(lm, r, c); });
  // A current's field and EMF, from the positions and velocities (what a current law reads).
  if (c.field_index >= 0)
    tetherField(model.environment, ws.environment, lm.tether, c, c.tether,
                ws.fields[c.field_index]);
}

void applyLoadFunction(const Model& model, Workspace& ws) {
  if (!ws.loadFunction()) return;
  for (auto& l : ws.data().loads) l.clear();
  ws.loadFunction()(ws.data().t, model, ws, ws.data().loads);
}

void linkTerms(const Model& model, WorkspaceData& ws, int k) {
  LinkCache& c = ws.links[k];
  forKind<ChainKind>(model.links[k].kind, [&](auto kind) { kind.terms(model, ws, k); });
  // Acceleration bias of the joint at this link's root: D_k'' = B_{k-1} v_{k-1}' + gamma_k.
  const int parent = model.links[k].parent;
  if (parent < 0) {
    // A pinned first link's root follows its orbit; a free root has no joint. A perturbed orbit
    // feels what link 0 feels, per unit mass (T 63).
    if (k == 0 && model.pinned_orbit.present())
      ws.orbit_state.a =
          pointMassAcceleration(model.orbit.mu(), ws.orbit_state.r) + c.environment.force / c.m;
    c.gamma = model.links[k].layout.hasRootState() ? Vec3::Zero() : ws.orbit_state.a;
  } else {
    const LinkCache& p = ws.links[parent];
    const Vec3 wdot_bias = forKind<ChainKind>(model.links[parent].kind,
                                              [&](auto kind) { return kind.omegadotBias(p); });
    const Vec3& w = p.omega_B;
    c.gamma.noalias() = p.T * (wdot_bias.cross(p.p_B) + w.cross(w.cross(p.p_B)) +
                               2.0 * w.cross(p.pdot_B) + p.pddot_presc_B);
  }
}

}  // namespace detail

void computePositions(const Model& model, Workspace& ws, double t, const double* y,
                      ProfileSide side) {
  detail::beginEvaluation(model, ws, t, side, y);
  for (int k = 0; k < model.numLinks(); ++k) detail::linkPositions(model, ws.data(), k, y);
}

void computeVelocities(const Model& model, Workspace& ws, const double* y) {
  for (int k = 0; k < model.numLinks(); ++k) detail::linkVelocities(model, ws.data(), k, y);
}

void computeLinkTerms(const Model& model, Workspace& ws) {
  detail::applyControl(model, ws);
  detail::applyLoadFunction(model, ws);
  for (int k = 0; k < model.numLinks(); ++k) detail::linkTerms(model, ws.data(), k);
}

namespace {

// Link k's part of ydot from its state and its accelerations c.vdot.
void writeLinkDerivative(const Model& model, const detail::WorkspaceData& ws, int k,
                         const double* y, double* ydot) {
  const LinkModel& lm = model.links[k];
  const LinkLayout& L = lm.layout;
  const LinkCache& c = ws.links[k];
  if (L.hasRootState()) {
    const double* v = L.root_velocity.of(y);
    double* pd = L.root_position.of(ydot);
    double* vd = L.root_velocity.of(ydot);
    // Encke: the deviation from its part's reference orbit (theory.md 11.6, 7.4)
    const Vec3& a_ref = L.part_reference.present() ? c.part_reference.state.a : ws.orbit_state.a;
    for (int i = 0; i < 3; ++i) {
      pd[i] = v[i];
      vd[i] = c.vdot[i] - a_ref[i];
    }
  }
  if (!L.reel_length.empty()) {  // a controlled reel
    *L.reel_length.of(ydot) = c.tether.ldot;
    *L.reel_rate.of(ydot) = c.tether.lddot;
    if (!L.reel_integral.empty()) *L.reel_integral.of(ydot) = c.tether.reel_integral_rate;
    if (!L.reel_held.empty()) *L.reel_held.of(ydot) = 0.0;  // (held between samples, T 78b)
    if (!L.reel_lagged.empty()) *L.reel_lagged.of(ydot) = c.tether.reel_lag_rate;  // (T 78c)
  }
  double* pulse_end_rate = L.pulse_end.of(ydot);  // (constant between samples, T 80a)
  for (int j = 0; j < L.pulse_end.size; ++j) pulse_end_rate[j] = 0.0;
  if (!L.offset.empty()) {  // a controlled attachment: its parent holds d, ddot and dddot
    const LinkCache& p = ws.links[lm.parent];
    Vec3::Map(L.offset.of(ydot)) = p.pdot_B;
    Vec3::Map(L.offset_rate.of(ydot)) = p.pddot_presc_B;
  }
  const StateSlice rates = L.rates();
  double* rd = rates.of(ydot);
  for (int i = 0; i < rates.size; ++i) rd[i] = c.vdot[3 + i];
  detail::forKind<detail::ChainKind>(lm.kind,
                                     [&](auto kind) { kind.coordinateRates(L, c, y, ydot); });
}

}  // namespace

bool evaluateDerivative(const Model& model, Workspace& ws, double t, const double* y, double* ydot,
                        ProfileSide side) {
  const int n = model.numLinks();
  detail::beginEvaluation(model, ws, t, side, y);
  detail::WorkspaceData& d = ws.data();
  bool definite = true;
  // Outward pass. User loads see the whole chain's kinematics, so with a load function the
  // kinematics run as a pass of their own first; the arithmetic is the same either way.
  // So do the controlled reels: their acceleration is set by the control law.
  const bool kinematics_first = static_cast<bool>(ws.loadFunction()) || d.has_actuators;
  if (kinematics_first) {
    for (int k = 0; k < n; ++k) {
      detail::linkPositions(model, d, k, y);
      detail::linkVelocities(model, d, k, y);
    }
    detail::applyControl(model, ws);
    detail::applyLoadFunction(model, ws);
  }
  for (int k = 0; k < n; ++k) {
    if (!kinematics_first) {
      detail::linkPositions(model, d, k, y);
      detail::linkVelocities(model, d, k, y);
    }
    detail::linkTerms(model, d, k);
    definite = detail::eliminateJoint(model, d, k) && definite;
  }
  // Inward pass.
  if (d.tension_reels.empty()) {
    for (int k = n - 1; k >= 0; --k) {
      detail::substituteJoint(model, d, k, definite);
      writeLinkDerivative(model, d, k, y, ydot);
    }
  } else {  // the reels' lddot from their l equations, by superposition (theory.md 5.2)
    for (int k = n - 1; k >= 0; --k) detail::substituteJoint(model, d, k, definite);
    detail::solveTensionReels(model, ws);
    for (int k = n - 1; k >= 0; --k) writeLinkDerivative(model, d, k, y, ydot);
  }
  // A perturbed pinned link's orbit, as its deviation from the reference (T 63).
  const PinnedOrbitLayout& pin = model.pinned_orbit;
  if (pin.present())
    for (int i = 0; i < 3; ++i) {
      pin.position.of(ydot)[i] = pin.velocity.of(y)[i];
      pin.velocity.of(ydot)[i] = d.orbit_state.a[i] - d.reference_state.a[i];
    }
  // The reference orbits' blocks are constant between re-basings (theory.md 11.6, 7.4).
  const ReferenceLayout& R = model.reference;
  std::fill(ydot + R.position.start, ydot + R.position.start + R.size(), 0.0);
  for (int k : model.separated_roots) {
    const ReferenceLayout& part = model.links[k].layout.part_reference;
    std::fill(ydot + part.position.start, ydot + part.position.start + part.size(), 0.0);
  }
  bool finite = true;
  for (int i = 0; i < model.stateSize(); ++i)
    if (!std::isfinite(ydot[i])) finite = false;
  return finite;
}

}  // namespace tethys
