// Tethers in any attitude (docs/theory.md 3.6): a rigid tether tumbling end over end in its
// orbit plane, cartwheeling out of it through roll +-90 deg, and both at once, against an
// independent model written here, and the invariants of a flexible chain across its changes of
// chart; and the angle columns an engineer reads (theory.md 13.3) against the rod's.
//
// The independent model: a rigid rod pinned at one end to a point on the Kepler orbit, free at
// the other, in the truncated field of T 9 (the one tethys uses along a tether). Its direction u
// (a unit vector in P) obeys, about the pin,
//     u x uddot = tau / J,  tau = 3 mu J / R^3 (u . Rhat) (u x Rhat),  J = int s^2 dm,
// because the pin's acceleration -mu Rhat / R^2 cancels the field's uniform part (T 9's
// -mu/D^3 (d + r - 3 (dhat . r) dhat) less the pin's -mu d/D^3); with u . uddot = -|udot|^2:
//     uddot = 3 mu / R^3 (u . Rhat) (u x Rhat) x u - |udot|^2 u,
// for any mass distribution along the rod. It is integrated in Cartesian coordinates (no
// angles, no chart) with ARKODE's 8th-order Fehlberg method at rtol 1e-12.
#include <arkode/arkode_erkstep.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <utility>
#include <vector>

#include "../support/invariant_record.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/model.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

constexpr double kOrbitRadius = 7.0e6;  // [m] circular orbit of the pin

// A rigid body with its centre of mass at its origin and a spherical inertia [kg], [kg m^2].
LinkSpec body(const char* name, double mass, double inertia) {
  LinkSpec b;
  b.name = name;
  b.kind = LinkKind::kRigid;
  b.rigid.mass = mass;
  b.rigid.inertia_cm = Mat3::Identity() * inertia;
  return b;
}

// A 1 km tether of 5 g/m with `modes` modes per direction, starting at these angle rates.
LinkSpec tetherLink(double ea, int modes, double pitch_rate, double roll_rate) {
  LinkSpec t;
  t.name = "tether";
  t.kind = LinkKind::kTether;
  t.tether.length = Profile::constant(1000.0);
  t.tether.density = 5e-3;
  t.tether.ea = ea;
  t.tether.n_longitudinal = t.tether.n_in_plane = t.tether.n_out_of_plane = modes;
  t.initial.pitch_rate = pitch_rate;
  t.initial.roll_rate = roll_rate;
  return t;
}

SystemSpec onCircularOrbit(FirstLinkMode first_link, std::vector<LinkSpec> links) {
  SystemSpec spec;
  spec.orbit.semi_major_axis = kOrbitRadius;
  spec.orbit.first_link = first_link;
  spec.links = std::move(links);
  return spec;
}

// A point-like station pinned to the orbit and a rigid tether with a free end.
Model pendulum(double pitch, double roll, double pitch_rate, double roll_rate) {
  LinkSpec tether = tetherLink(1e5, 0, pitch_rate, roll_rate);
  tether.initial.pitch = pitch;
  tether.initial.roll = roll;
  return compile(onCircularOrbit(FirstLinkMode::kPinned, {body("station", 1000.0, 1.0), tether}));
}

struct Rod {
  KeplerOrbit orbit;
};

int rodRhs(double t, N_Vector yv, N_Vector ydv, void* user) {
  const Rod& rod = *static_cast<Rod*>(user);
  const double* y = N_VGetArrayPointer(yv);
  double* yd = N_VGetArrayPointer(ydv);
  const Vec3 u(y), udot(y + 3);
  const Vec3 R = rod.orbit.at(t).r;
  const double Rn = R.norm();
  const Vec3 Rhat = R / Rn;
  const double mu = rod.orbit.mu();
  const Vec3 uddot =
      3.0 * mu / (Rn * Rn * Rn) * u.dot(Rhat) * u.cross(Rhat).cross(u) - udot.squaredNorm() * u;
  for (int i = 0; i < 3; ++i) {
    yd[i] = udot[i];
    yd[3 + i] = uddot[i];
  }
  return 0;
}

// The rod's direction at `times` from u(0), udot(0): those of the model's tether (link 1) in its
// initial state.
std::vector<Vec3> rodDirections(const Model& model, const std::vector<double>& times) {
  const VecX y0 = initialState(model);
  Workspace ws(model);
  computePositions(model, ws, 0.0, y0.data());
  computeVelocities(model, ws, y0.data());
  const LinkView v0 = ws.link(1);
  const Vec3 u0 = v0.attitude.col(0);
  const Vec3 udot0 = v0.attitude * v0.angular_velocity_B.cross(Vec3::UnitX());
  const KeplerOrbit& orbit = model.orbit;
  SUNContext ctx;
  EXPECT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  N_Vector y = N_VNew_Serial(6, ctx);
  for (int i = 0; i < 3; ++i) {
    NV_Ith_S(y, i) = u0[i];
    NV_Ith_S(y, 3 + i) = udot0[i];
  }
  Rod rod{orbit};
  void* mem = ERKStepCreate(rodRhs, 0.0, y, ctx);
  ERKStepSetTableNum(mem, ARKODE_FEHLBERG_13_7_8);
  ERKStepSStolerances(mem, 1e-12, 1e-14);
  ERKStepSetUserData(mem, &rod);
  ERKStepSetMaxNumSteps(mem, 1000000);
  std::vector<Vec3> out;
  double t = 0.0;
  for (double tout : times) {
    if (tout > 0.0) EXPECT_GE(ERKStepEvolve(mem, tout, y, &t, ARK_NORMAL), 0);
    out.push_back(Vec3(N_VGetArrayPointer(y)).normalized());
  }
  ERKStepFree(&mem);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return out;
}

// tethys's tether direction at every output against the rod's; returns the run's result.
struct Comparison {
  SimulationResult run;
  double worst = 0.0;        // largest |u - u_rod| over the outputs
  double max_normal = 0.0;   // largest |u . z_P|: 1 is the tether along the orbit normal
  int normal_crossings = 0;  // sign changes of u . z_P: two per revolution out of the plane
};

Comparison compareWithRod(const Model& model, double duration) {
  const VecX y0 = initialState(model);
  Workspace ws(model);
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = 20.0;
  sim.method = IntegratorMethod::kExplicit;
  sim.rtol = sim.atol = 1e-12;
  std::vector<double> times;
  std::vector<Vec3> directions;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    computePositions(model, ws, t, y);
    times.push_back(t);
    directions.push_back(ws.link(1).attitude.col(0));
    return true;
  };
  Comparison c;
  c.run = simulate(model, sim, y0, cb);
  EXPECT_TRUE(c.run.ok) << c.run.error;
  const std::vector<Vec3> rod = rodDirections(model, times);
  for (size_t i = 0; i < times.size(); ++i) {
    c.worst = std::max(c.worst, (directions[i] - rod[i]).norm());
    c.max_normal = std::max(c.max_normal, std::abs(rod[i].z()));
    if (i > 0 && (rod[i].z() > 0.0) != (rod[i - 1].z() > 0.0)) ++c.normal_crossings;
  }
  std::printf("%ld changes of chart; |u . z_P| up to %.6f, %d sign changes; |u - u_rod| <= %.3g\n",
              c.run.chart_switches, c.max_normal, c.normal_crossings, c.worst);
  return c;
}

constexpr double kDeg = kPi / 180.0;

// Ten revolutions in 3000 s (the gravity gradient, 3 n^2, is 1 % of the spin's omega^2). The
// bound 1e-6 of the length is the issue's; the two models agree to 2.5e-10 to 5.1e-10 (printed).
TEST(Tumbling, EndOverEndInThePlane) {
  const Comparison c = compareWithRod(pendulum(0.0, 0.0, 0.021, 0.0), 3000.0);
  EXPECT_EQ(c.run.chart_switches, 0);  // the roll stays 0
  EXPECT_EQ(c.max_normal, 0.0);
  EXPECT_LT(c.worst, 1e-6);
}

// A roll rate alone: the tether passes over the orbit normal (roll +-90 deg in P) ten times.
// After each change of chart the motion is a great circle tilted in the new chart, so the
// changes become rare (4 in this run), whatever the revolutions.
TEST(Tumbling, CartwheelThroughRollNinety) {
  const Comparison c = compareWithRod(pendulum(0.0, 0.0, 0.0, 0.021), 3000.0);
  EXPECT_GE(c.run.chart_switches, 1);
  EXPECT_GT(c.max_normal, std::sin(85.0 * kDeg));
  EXPECT_GE(c.normal_crossings, 18);
  EXPECT_LT(c.worst, 1e-6);
}

TEST(Tumbling, BothAtOnceFromAnInclinedStart) {
  const Comparison c = compareWithRod(pendulum(20.0 * kDeg, 70.0 * kDeg, 0.013, -0.017), 3000.0);
  EXPECT_GE(c.run.chart_switches, 1);  // from roll 70 deg, at t = 0
  EXPECT_GT(c.max_normal, std::sin(80.0 * kDeg));
  EXPECT_GE(c.normal_crossings, 10);
  EXPECT_LT(c.worst, 1e-6);
}

// The time series' angles (theory.md 13.3) against the rod's direction in the orbital frame of
// the pin's orbit: its pitch unwrapped on a 1 s grid (a turn of at most 1.3 deg between points,
// where the nearest branch is the right one), roll asin(-u_z) and angle from the vertical.
struct AngleErrors {
  double pitch = 0.0, roll = 0.0, vertical = 0.0;  // [deg] largest differences
  double last_pitch = 0.0;                         // [deg] the column at the last output
  double last_rod_pitch = 0.0;                     // [deg] the rod's there
  double last_nearest = 0.0;  // [deg] the principal values unwrapped row to row, there
  double pitch_min = 1e300, pitch_max = -1e300;  // [deg] the column's range
};

AngleErrors anglesAgainstRod(const Model& model, double duration, double output_interval) {
  const VecX y0 = initialState(model);
  Workspace ws(model);
  std::vector<double> fine;
  for (double t = 0.0; t <= duration + 0.5; t += 1.0) fine.push_back(t);
  const std::vector<Vec3> rod = rodDirections(model, fine);
  std::vector<double> rod_pitch(fine.size());
  for (size_t i = 0; i < fine.size(); ++i) {
    const OrbitState o = model.orbit.at(fine[i]);
    const Vec3 e = orbitalFrame(o.r, o.v).transpose() * rod[i];
    rod_pitch[i] = std::atan2(e.y(), e.x());
    if (i > 0) rod_pitch[i] += 2 * kPi * std::round((rod_pitch[i - 1] - rod_pitch[i]) / (2 * kPi));
  }
  const OutputTable table(model);
  const int pitch = table.index("tether.pitch_deg"), roll = table.index("tether.roll_deg");
  const int vertical = table.index("tether.vertical_angle_deg");
  EXPECT_GE(std::min({pitch, roll, vertical}), 0);
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = output_interval;
  sim.method = IntegratorMethod::kExplicit;
  sim.rtol = sim.atol = 1e-12;
  OutputState state;
  std::vector<double> row;
  AngleErrors err;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    table.row(model, ws, t, y, row, &state);
    const size_t i = static_cast<size_t>(std::lround(t));  // output times are whole seconds
    const OrbitState o = model.orbit.at(t);
    const Vec3 e = orbitalFrame(o.r, o.v).transpose() * rod[i];
    const double to_deg = 180.0 / kPi;
    err.pitch = std::max(err.pitch, std::abs(row[pitch] - rod_pitch[i] * to_deg));
    err.roll = std::max(err.roll, std::abs(row[roll] - std::asin(-e.z()) * to_deg));
    err.vertical = std::max(err.vertical, std::abs(row[vertical] - std::acos(e.x()) * to_deg));
    const double principal = std::remainder(row[pitch], 360.0);
    err.last_nearest = t == 0.0
                           ? principal
                           : principal + 360.0 * std::round((err.last_nearest - principal) / 360.0);
    err.last_pitch = row[pitch];
    err.last_rod_pitch = rod_pitch[i] * to_deg;
    err.pitch_min = std::min(err.pitch_min, row[pitch]);
    err.pitch_max = std::max(err.pitch_max, row[pitch]);
    return true;
  };
  const SimulationResult r = simulate(model, sim, y0, cb);
  EXPECT_TRUE(r.ok) << r.error;
  std::printf("pitch %.4g to %.4g deg; differences: pitch %.3g, roll %.3g, vertical %.3g deg\n",
              err.pitch_min, err.pitch_max, err.pitch, err.roll, err.vertical);
  return err;
}

// Ten revolutions end over end, written every 250 s: 285 deg of turning between rows (unwrapped
// row to row, the principal values lose revolutions); the column counts every one of them.
TEST(Tumbling, PitchColumnCountsTheRevolutions) {
  const AngleErrors e = anglesAgainstRod(pendulum(0.0, 0.0, 0.021, 0.0), 3000.0, 250.0);
  EXPECT_GT(std::abs(e.last_nearest - e.last_rod_pitch), 300.0);  // (what the test would catch)
  EXPECT_LT(e.pitch, 1e-4);  // [deg] (1e-6 of the length is 5.7e-5 deg)
  EXPECT_LT(e.vertical, 1e-4);
  EXPECT_LT(e.roll, 1e-9);
  EXPECT_GT(e.last_pitch, 9.5 * 360.0);  // 0.021 rad/s less n for 3000 s: about 9.6 turns
}

// A tether hanging below its pin, librating through pitch 180 deg in and out of the plane: the
// pitch column stays near 180 (it jumped between -180 and 180), the angle from the vertical near
// 180.
TEST(Tumbling, HangingTetherHasAContinuousPitch) {
  const AngleErrors e =
      anglesAgainstRod(pendulum(178.0 * kDeg, 1.0 * kDeg, 0.0003, 0.0), 6000.0, 10.0);
  EXPECT_GT(e.pitch_min, 170.0);
  EXPECT_LT(e.pitch_max, 190.0);
  EXPECT_LT(e.pitch, 1e-4);
  EXPECT_LT(e.roll, 1e-4);
  EXPECT_LT(e.vertical, 1e-4);
}

// A free chain (station, flexible tether with one mode per direction, subsatellite) tumbling
// in its plane (no change of chart) and out of it (through roll 90 deg, with changes): the
// energy and the angular momentum drift no more across the changes of chart than without
// them (the changes are exact, tether_chart_test). Measured drifts are printed.
struct Drift {
  long changes = 0;
  double energy = 0.0, angular_momentum = 0.0;  // largest |E - E0| / K_rel(0), |H - H0| / |H_rel|
};

Drift flexibleTumble(double pitch_rate, double roll_rate) {
  LinkSpec tether = tetherLink(2e5, 1, pitch_rate, roll_rate);
  tether.initial.longitudinal = {0.01};  // [m] taut under the spin
  tether.initial.in_plane = {0.5};
  tether.initial.out_of_plane = {-0.3};
  const Model model =
      compile(onCircularOrbit(FirstLinkMode::kFree, {body("station", 1000.0, 500.0), tether,
                                                     body("subsatellite", 50.0, 5.0)}));
  SimulationSpec sim;
  sim.duration = 1500.0;
  sim.output_interval = 10.0;
  sim.method = IntegratorMethod::kExplicit;
  sim.rtol = sim.atol = 1e-10;
  testing::InvariantRecord rec;
  const SimulationResult r = testing::recordRun(model, sim, rec);
  EXPECT_TRUE(r.ok) << r.error;
  Drift d;
  d.changes = r.chart_switches;
  for (double e : rec.energy) d.energy = std::max(d.energy, std::abs(e) / rec.energy_rel0);
  d.angular_momentum = rec.angmom_drift;
  std::printf(
      "pitch rate %g, roll rate %g rad/s: %ld changes of chart, energy drift %.3g, "
      "angular momentum drift %.3g\n",
      pitch_rate, roll_rate, d.changes, d.energy, d.angular_momentum);
  return d;
}

TEST(Tumbling, FlexibleChainKeepsItsInvariantsAcrossChanges) {
  const Drift in_plane = flexibleTumble(0.02, 0.0);
  const Drift out_of_plane = flexibleTumble(0.0, 0.02);
  EXPECT_EQ(in_plane.changes, 0);
  EXPECT_GE(out_of_plane.changes, 1);
  // The same tolerance, the same spin: drifts within a factor of 3 of each other (rounding and
  // step-size noise), and small in absolute terms.
  EXPECT_LT(out_of_plane.energy, 3.0 * in_plane.energy + 1e-12);
  EXPECT_LT(out_of_plane.angular_momentum, 3.0 * in_plane.angular_momentum + 1e-12);
  EXPECT_LT(out_of_plane.energy, 1e-6);
}

}  // namespace
}  // namespace tethys
