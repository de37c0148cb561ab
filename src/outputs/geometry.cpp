// The geometry record (include/tethys/geometry.hpp, docs/scenario.md "Geometry").
#include "tethys/geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "chain/workspace.hpp"
#include "compile/compile.hpp"
#include "mechanics/links.hpp"
#include "tethys/invariants.hpp"
#include "tethys/outputs.hpp"

namespace tethys {

int GeometryField::count() const {
  int n = 1;
  for (int s : shape) n *= s;
  return n;
}

BodyBox bodyBox(const RigidModel& body) {
  BodyBox box;
  const double m = body.mass;
  const Vec3 c = body.first_moment_B / m;
  // About the centre of mass (parallel axes): J_c = J_o - m (|c|^2 1 - c c^T).
  const Mat3 J =
      body.inertia_origin_B - m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (J + J.transpose()));
  Mat3 axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  const Vec3 I = eig.eigenvalues();
  // A uniform box a x b x c: I_1 = m (b^2 + c^2) / 12 and so on, so a^2 = 6 (I_2 + I_3 - I_1) / m
  // (T 57). A body's moments obey the triangle inequality, so a^2 >= 0 up to rounding.
  for (int i = 0; i < 3; ++i) {
    const double sq = 6.0 * (I.sum() - 2.0 * I[i]) / m;
    box.size_m[i] = std::sqrt(std::max(sq, 0.0));
  }
  box.body_from_box = Quat(axes).normalized();
  box.center_of_mass_B = c;
  return box;
}

int GeometryLayout::add(std::string name, std::string unit, std::vector<int> shape,
                        std::string meaning) {
  GeometryField f{std::move(name), std::move(unit), std::move(meaning), std::move(shape),
                  record_size_};
  record_size_ += f.count();
  fields_.push_back(std::move(f));
  return fields_.back().offset;
}

namespace {

std::vector<LinkModel> recordedLinks(const Model& model, const std::vector<EventSpec>& events) {
  std::vector<LinkModel> links;
  for (PlannedLink& p : plannedLinks(model, events)) links.push_back(std::move(p.link));
  return links;
}

int countTethers(const std::vector<LinkModel>& links) {
  return static_cast<int>(
      std::count_if(links.begin(), links.end(), [](const LinkModel& l) { return l.isTether(); }));
}

}  // namespace

GeometryLayout::GeometryLayout(const Model& model, int tether_points,
                               const std::vector<EventSpec>& events)
    : GeometryLayout(tether_points, recordedLinks(model, events)) {}

GeometryLayout::GeometryLayout(int tether_points, std::vector<LinkModel> links)
    : GeometryLayout(static_cast<int>(links.size()) - countTethers(links), countTethers(links),
                     tether_points) {
  links_ = std::move(links);
  for (int k = 0; k < static_cast<int>(links_.size()); ++k) {
    names_.push_back(links_[k].name);
    (links_[k].isTether() ? tethers_ : bodies_).push_back(k);
  }
}

long GeometryLayout::recordSize(long bodies, long tethers, int tether_points) {
  return GeometryLayout(static_cast<int>(bodies), static_cast<int>(tethers), tether_points)
      .recordSize();
}

GeometryLayout::GeometryLayout(int nb, int nt, int tether_points) {
  if (tether_points < 2 || tether_points > ModalIntegrals::kProbeIntervals + 1)
    throw std::invalid_argument("geometry: 2 to 65 points per tether");
  for (int i = 0; i < tether_points; ++i)
    xi_.push_back(static_cast<double>(i) / (tether_points - 1));
  const int np = tether_points;
  time_ = add("time_s", "s", {}, "time");
  cm_r_ = add("cm_position_eci_m", "m", {3}, "centre of mass, ECI");
  cm_v_ = add("cm_velocity_eci_m_s", "m/s", {3}, "its velocity, ECI");
  frame_q_ = add("orbital_frame_quat_eci", "-", {4},
                 "orbital frame (x radial, y along track, z orbit normal) to ECI, w x y z");
  body_r_ = add("body_position_m", "m", {nb, 3},
                "each body's centre of mass from the system's, orbital-frame axes");
  body_r_eci_ = add("body_position_eci_m", "m", {nb, 3}, "each body's centre of mass, ECI");
  body_q_ = add("body_quat", "-", {nb, 4}, "body axes to orbital axes, w x y z");
  body_q_eci_ = add("body_quat_eci", "-", {nb, 4}, "body axes to ECI axes, w x y z");
  points_ = add("tether_points_m", "m", {nt, np, 3},
                "material points at xi from the system's centre of mass, orbital-frame axes");
  tension_ = add("tether_tension_n", "N", {nt, np},
                 "EA eps at the points (tension-only: max(eps, 0)); without longitudinal modes, "
                 "the end tensions interpolated");
  slack_ = add("tether_slack", "0/1", {nt}, "as the time series' <tether>.slack");
  length_ = add("tether_length_m", "m", {nt}, "l(t)");
  angles_ = add("tether_angles_deg", "deg", {nt, 3},
                "as the time series' <tether>.vertical_angle_deg, .pitch_deg (continued through "
                "+-180) and .roll_deg");
}

const GeometryField& GeometryLayout::field(const std::string& name) const {
  for (const GeometryField& f : fields_)
    if (f.name == name) return f;
  throw std::out_of_range("no geometry field " + name);
}

namespace {

void putQuat(const Mat3& R, double* out) {
  const Quat q = Quat(R).normalized();
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

void putVec(const Vec3& v, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}

}  // namespace

void GeometryLayout::record(const Model& model, const Workspace& ws, double t, double* out,
                            const OutputState* state) const {
  const OutputState own = state ? OutputState{} : outputState(model, ws, t);
  const OutputState& s = state ? *state : own;
  const Invariants& inv = s.inv;
  const Mat3& L = s.L;  // the time series' angles' frame (P)
  const Mat3& E = model.eci_from_P;
  const Vec3 r_ref = ws.referenceOrbit().r;
  out[time_] = t;
  putVec(E * inv.r_cm, out + cm_r_);
  putVec(E * inv.v_cm, out + cm_v_);
  putQuat(E * L, out + frame_q_);
  // A point at D_rel + T x (relative to the reference orbit) from the centre of mass, orbital axes
  // (docs/theory.md T 56).
  auto fromCm = [&](const LinkCache& c, const Vec3& x_B) {
    return Vec3(L.transpose() * (c.D_rel + c.T * x_B - inv.r_cm_rel));
  };
  const std::vector<int> index = linkIndices(model, names_);  // (-1: not there yet, NaN)
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto absent = [&](int offset, int count) { std::fill(out + offset, out + offset + count, nan); };
  for (size_t b = 0; b < bodies_.size(); ++b) {
    if (index[bodies_[b]] < 0) {
      for (int f : {body_r_, body_r_eci_}) absent(f + 3 * b, 3);
      for (int f : {body_q_, body_q_eci_}) absent(f + 4 * b, 4);
      continue;
    }
    const LinkCache& c = ws.data().links[index[bodies_[b]]];
    const Vec3 cm_B = c.S_B / c.m;
    putVec(fromCm(c, cm_B), out + body_r_ + 3 * b);
    putVec(E * (r_ref + c.D_rel + c.T * cm_B), out + body_r_eci_ + 3 * b);
    putQuat(L.transpose() * c.T, out + body_q_ + 4 * b);
    putQuat(E * c.T, out + body_q_eci_ + 4 * b);
  }
  const int np = tetherPoints();
  VecX basis;
  for (size_t j = 0; j < tethers_.size(); ++j) {
    const int k = index[tethers_[j]];
    if (k < 0) {
      absent(points_ + 3 * j * np, 3 * np);
      absent(tension_ + j * np, np);
      absent(slack_ + j, 1);
      absent(length_ + j, 1);
      absent(angles_ + 3 * j, 3);
      continue;
    }
    const TetherModel& tm = model.links[k].tether;
    const LinkCache& c = ws.data().links[k];
    const TetherCache& tc = c.tether;
    const TetherOutputs& o = s.tethers[k];
    if (model.links[k].isBeads()) {  // its polyline and its segments' tensions (theory.md 15)
      for (int i = 0; i < np; ++i) {
        putVec(fromCm(c, detail::beadPointAt(c.beads.offset, xi_[i])),
               out + points_ + 3 * (j * np + i));
        out[tension_ + j * np + i] =
            c.beads.segments.tension[detail::beadSegmentAt(tm.beads, xi_[i])];
      }
    } else {
      const ModalIntegrals& mi = tm.modal();
      for (int i = 0; i < np; ++i) {
        mi.basisAt(xi_[i], basis);
        putVec(fromCm(c, tc.Cg * basis), out + points_ + 3 * (j * np + i));  // g = l xi i + Phi d
        double tension;
        if (mi.nx > 0) {
          const Vec3 slope = mi.slopeAt(xi_[i], tc.delta.data());
          const double eps = detail::axialStrain(slope.x(), slope.y(), slope.z(), tc.l);
          tension = tm.ea * (tm.tension_only ? std::max(eps, 0.0) : eps);
        } else {
          tension = (1.0 - xi_[i]) * o.tension_base + xi_[i] * o.tension_tip;
        }
        out[tension_ + j * np + i] = tension;
      }
    }
    out[slack_ + j] = isSlack(tm, o) ? 1.0 : 0.0;
    out[length_ + j] = tc.l;
    const LinkAngles& angles = s.angles[k];
    out[angles_ + 3 * j] = angles.from_vertical * kRadToDeg;
    out[angles_ + 3 * j + 1] = angles.pitch * kRadToDeg;
    out[angles_ + 3 * j + 2] = angles.roll * kRadToDeg;
  }
}

}  // namespace tethys
