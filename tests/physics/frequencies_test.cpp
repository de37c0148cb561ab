// Small oscillations in a circular orbit against analytic frequencies (within 1 %).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_systems.hpp"
#include "../support/run_series.hpp"
#include "tethys/time_scales.hpp"

namespace tethys {
namespace {

SimulationSpec spec(double duration, double dt) {
  SimulationSpec s;
  s.duration = duration;
  s.output_interval = dt;
  s.rtol = 1e-10;
  s.atol = 1e-10;
  return s;
}

// Dumbbell: a 90 t platform on a prescribed circular orbit, a light rigid-rod tether (no modes)
// and a 500 kg tip body with small inertia attached at its centre of mass. Pendulum in the
// gravity-gradient field: pitch sqrt(3) n, roll 2 n (e.g. Beletsky, "Motion of an artificial
// satellite about its center of mass"; the paper's Fig. 5 tether libration shows the same).
TEST(Frequencies, TetherPitchAndRollLibration) {
  SystemSpec s = testing::stss3(2000.0, 0, FirstLinkMode::kPinned);
  s.links[2].rigid.center_of_mass.setZero();
  s.links[2].rigid.inertia_cm = Vec3(1, 1, 1).asDiagonal();
  s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  s.links[1].initial.pitch = 1.0 * kDegToRad;
  s.links[1].initial.roll = 0.5 * kDegToRad;
  const Model model = compile(s);
  const double n = model.orbit.meanMotion(), P = model.orbit.period();
  const auto r = testing::runSeries(model, initialState(model), spec(4 * P, 20.0));
  ASSERT_TRUE(r.result.ok) << r.result.error;
  const double Tp = testing::meanPeriod(r["time_s"], r["tether.pitch_deg"]);
  const double Tr = testing::meanPeriod(r["time_s"], r["tether.roll_deg"]);
  std::printf("pitch period %.2f s (analytic %.2f), roll period %.2f s (analytic %.2f)\n", Tp,
              2 * kPi / (std::sqrt(3) * n), Tr, 2 * kPi / (2 * n));
  EXPECT_NEAR(Tp / (2 * kPi / (std::sqrt(3.0) * n)), 1.0, 0.01);
  EXPECT_NEAR(Tr / (2 * kPi / (2.0 * n)), 1.0, 0.01);
}

// First longitudinal mode: the tether is a spring EA/l between the (pinned, 90 t) platform and
// the 500 kg tip mass. The one linear admissible function U_1 = x/l gives the Rayleigh-Ritz
// tether-mass correction m_eff = m_2 + rho l / 3 (kinetic energy of a linearly stretching rod;
// it agrees with the exact fixed-mass root of beta tan beta = rho l / m_2 to O((rho l/m_2)^2)).
// In orbit the gravity gradient and Coriolis terms add n^2 to omega^2 (Hill's equations), a
// 1e-5 relative effect here.
TEST(Frequencies, FirstLongitudinalMode) {
  SystemSpec s = testing::stss3(1000.0, 0, FirstLinkMode::kPinned);
  s.links[1].tether.n_longitudinal = 1;
  s.links[1].tether.damping = 0.0;
  s.links[2].rigid.center_of_mass.setZero();
  s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  s.links[1].initial.longitudinal_equilibrium = true;
  s.links[1].initial.longitudinal_rate = {0.01};
  const Model model = compile(s);
  const double l = 1000.0, rho = 4.9e-3, m2 = 500.0, EA = 61645.0;
  const double w =
      std::sqrt(EA / (l * (m2 + rho * l / 3.0)) + std::pow(model.orbit.meanMotion(), 2));
  const auto r = testing::runSeries(model, initialState(model), spec(600.0, 0.25));
  ASSERT_TRUE(r.result.ok) << r.result.error;
  const double T = testing::meanPeriod(r["time_s"], r["tether.long1_m"]);
  std::printf("longitudinal period %.4f s (analytic %.4f s)\n", T, 2 * kPi / w);
  EXPECT_NEAR(T * w / (2 * kPi), 1.0, 0.01);
}

// First transverse modes: a taut string fixed at both ends (the end bodies outweigh the tether
// 50:1) under the gravity-gradient tension: omega = (pi/l) sqrt(T/rho). With one linear
// longitudinal mode the model's tension is uniform, T = EA delta_x / l at equilibrium. A 2 km
// tether keeps n^2/omega^2 (the orbital correction) below 1e-3.
TEST(Frequencies, FirstTransverseModes) {
  SystemSpec s = testing::stss3(2000.0, 1, FirstLinkMode::kPinned);
  s.links[1].tether.damping = 0.0;
  s.links[2].rigid.center_of_mass.setZero();
  s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  s.links[1].initial.longitudinal_equilibrium = true;
  s.links[1].initial.in_plane = {0.05};
  s.links[1].initial.out_of_plane = {0.05};
  const Model model = compile(s);
  const VecX y0 = initialState(model);
  const auto r = testing::runSeries(model, y0, spec(1500.0, 1.0));
  ASSERT_TRUE(r.result.ok) << r.result.error;
  const double l = 2000.0, rho = 4.9e-3, EA = 61645.0;
  const double T = EA * r["tether.long1_m"][0] / l;
  const double w = kPi / l * std::sqrt(T / rho);
  const double Ty = testing::meanPeriod(r["time_s"], r["tether.inplane1_m"]);
  const double Tz = testing::meanPeriod(r["time_s"], r["tether.outplane1_m"]);
  std::printf("tension %.4f N; in-plane period %.3f s, out-of-plane %.3f s (string %.3f s)\n", T,
              Ty, Tz, 2 * kPi / w);
  EXPECT_NEAR(Ty * w / (2 * kPi), 1.0, 0.01);
  EXPECT_NEAR(Tz * w / (2 * kPi), 1.0, 0.01);
}

// Pitch of a single rigid satellite (N = 1) with principal axes along the orbital frame:
// omega = n sqrt(3 (I_y - I_x) / I_z) (gravity-gradient torque about the orbit normal).
TEST(Frequencies, SingleRigidBodyPitch) {
  const Model model = compile(testing::loneBody(500e3));
  const double n = model.orbit.meanMotion();
  const double w = n * std::sqrt(3.0 * (300.0 - 100.0) / 350.0);
  const auto r =
      testing::runSeries(model, initialState(model), spec(3 * model.orbit.period(), 10.0));
  ASSERT_TRUE(r.result.ok) << r.result.error;
  const double T = testing::meanPeriod(r["time_s"], r["body.pitch_deg"]);
  std::printf("rigid pitch period %.2f s (analytic %.2f s)\n", T, 2 * kPi / w);
  EXPECT_NEAR(T * w / (2 * kPi), 1.0, 0.01);
}

// Static equilibrium stretch of the station case in the Fig. 6 geometry (offset (1, 0, 0) m,
// no lever on the subsatellite, all angles zero). Reference: the paper's initial deflections,
// 1.304e-3 m at 200 m (Fig. 6 caption) and 14 m at 20 km (Fig. 5 caption), within 1 %; and the
// Rayleigh-Ritz balance of the one linear mode, with the exact central-force pull on the tip
// mass at L = d_x + l + delta above the pinned orbit of radius R (n^2 (R + L) - mu/(R + L)^2,
// which is 3 n^2 L (1 - L/R): the linear tidal formula overestimates it by 0.3 % at 20 km) and
// the linear tidal load 3 n^2 rho (d_x + x) on the tether:
//   (EA / l) delta = m_2 [n^2 (R + L) - mu / (R + L)^2] + 3 n^2 rho (d_x l / 2 + l^2 / 3),
// within 1e-3.
TEST(Equilibrium, StationStretchAt200mAnd20km) {
  for (double l : {200.0, 20000.0}) {
    SystemSpec s = testing::stss3(l, 1, FirstLinkMode::kPinned);
    s.links[1].attachment = VectorProfile::constant(Vec3(1, 0, 0));
    s.links[2].rigid.center_of_mass.setZero();
    s.links[1].initial.longitudinal_equilibrium = true;
    const Model model = compile(s);
    const VecX y = initialState(model);
    const double delta = y[model.links[1].layout.modal.start];
    const double n2 = std::pow(model.orbit.meanMotion(), 2), EA = 61645.0, rho = 4.9e-3, m2 = 500.0;
    const double R = model.orbit.semiMajorAxis(), mu = model.orbit.mu();
    double ritz = 0.0;
    for (int it = 0; it < 50; ++it) {
      const double L = 1.0 + l + ritz;
      ritz = (m2 * (n2 * (R + L) - mu / ((R + L) * (R + L))) + 3 * n2 * rho * (l / 2 + l * l / 3)) *
             l / EA;
    }
    const double paper = l == 200.0 ? 1.304e-3 : 14.0;
    std::printf("l = %.0f m: stretch %.6g m, Ritz %.6g m, paper %.6g m\n", l, delta, ritz, paper);
    EXPECT_NEAR(delta / ritz, 1.0, 1e-3);
    EXPECT_NEAR(delta / paper, 1.0, 0.01);
  }
}

// A free symmetric dumbbell (two 200 kg bodies attached at their centres of mass, 3 kg/km
// tether, one linear longitudinal mode) held relative to its centre of mass, which is on the
// reference orbit. Spinning about the orbit normal at the absolute rate W (W = n: no spin), each
// body at z = l/2 from the centre of mass needs m (W^2 + 2 n^2) z from the tether in the
// linear tidal field (2 n^2 z outward along the local vertical, W^2 z centripetal). With the
// tether's own load (W^2 + 2 n^2) rho (x - l/2) on U_1 = x/l the Rayleigh-Ritz balance is
//   (EA / l) delta = (W^2 + 2 n^2) l (m / 2 + rho l / 12),
// exact to O(l/R) ~ 1e-4 (the tidal field is linear only to that order). The run then stays at
// the equilibrium: without spin its longitudinal coordinate moves by less than 1e-4 of it; with
// spin the balance itself changes as the dumbbell turns, by 3 n^2 / W^2 = 5e-4 from the tidal
// term n^2 (3 cos^2 alpha - 1) and as much again from W^2, which the gravity-gradient torque
// changes by (3/2) n^2 / W per radian, so the bound is 3e-3 there. An equilibrium solved with
// the first body held on the reference orbit (the defect this guards against) is 4/3 of the
// closed form without spin and twice it with spin, and the run oscillates about the right one
// with that error as its amplitude.
TEST(Equilibrium, FreeDumbbellRelativeToItsCentreOfMass) {
  for (const auto& [l, spin_deg_s] : {std::pair{1000.0, 0.0}, std::pair{10.0, 5.0}}) {
    SystemSpec s = testing::biceps(l, 1, FirstLinkMode::kFree);
    s.links[1].tether.n_in_plane = s.links[1].tether.n_out_of_plane = 0;
    s.links[1].tether.damping = 0.0;
    s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
    s.links[1].initial.longitudinal_equilibrium = true;
    for (auto& link : s.links) link.initial.pitch_rate = spin_deg_s * kDegToRad;
    const Model model = compile(s);
    const VecX y = initialState(model);
    const double delta = y[model.links[1].layout.modal.start];
    const double n = model.orbit.meanMotion(), W = n + spin_deg_s * kDegToRad;
    const double EA = 61645.0, rho = 3.0e-3, m = 200.0;
    const double closed = (W * W + 2 * n * n) * l * (m / 2 + rho * l / 12) * l / EA;
    const auto r = testing::runSeries(model, y, spec(30.0, 0.05));
    ASSERT_TRUE(r.result.ok) << r.result.error;
    double swing = 0.0;
    for (double d : r["tether.long1_m"]) swing = std::max(swing, std::abs(d - delta));
    std::printf("l = %.0f m, spin %.0f deg/s: stretch %.6g m, closed form %.6g m, swing %.3g m\n",
                l, spin_deg_s, delta, closed, swing);
    EXPECT_NEAR(delta / closed, 1.0, 1e-3);
    EXPECT_LT(swing, (spin_deg_s == 0.0 ? 1e-4 : 3e-3) * delta);
  }
}

// The estimates `tethys check` prints (staticEstimates) are the closed forms they claim:
// pitch sqrt(3) n and roll 2 n libration, the reduced-mass spring of the first longitudinal mode
// with a third of the tether (the same Rayleigh estimate the FirstLongitudinalMode test checks
// against a run), and the string mode at the equilibrium's root tension.
TEST(Frequencies, CheckEstimatesAreTheirClosedForms) {
  SystemSpec s = testing::stss3(2000.0, 1, FirstLinkMode::kPinned);
  const StaticEstimates est = staticEstimates(s);
  ASSERT_TRUE(est.equilibrium_error.empty()) << est.equilibrium_error;
  const Model model = compile(s);
  const double n = model.orbit.meanMotion();
  auto period = [&](const std::string& what) {
    for (const TimeScale& t : est.scales)
      if (t.what == what) return t.period;
    ADD_FAILURE() << "no time scale '" << what << "'";
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(period("orbit"), model.orbit.period());
  EXPECT_NEAR(period("in-plane libration (pitch)") * std::sqrt(3.0) * n, 2 * kPi, 1e-12);
  EXPECT_NEAR(period("out-of-plane libration (roll)") * 2 * n, 2 * kPi, 1e-12);
  const double l = 2000.0, rho = 4.9e-3, EA = 61645.0, m_station = 90000.0, m_sub = 500.0;
  const double m_r = m_station * m_sub / (m_station + m_sub) + rho * l / 3.0;
  EXPECT_NEAR(period("tether first longitudinal mode"), 2 * kPi * std::sqrt(l * m_r / EA),
              1e-12 * period("tether first longitudinal mode"));
  ASSERT_EQ(est.tethers.size(), 1u);
  const TetherEquilibrium& t = est.tethers[0];
  EXPECT_GT(t.tension_base, 0.0);
  EXPECT_NEAR(period("tether first transverse (string) mode"),
              2 * l / std::sqrt(t.tension_base / rho), 1e-12 * l);
  // The equilibrium is the one initialState solves for (T 18).
  s.links[1].initial.longitudinal_equilibrium = true;
  const Model meq = compile(s);
  const VecX y = initialState(meq);
  EXPECT_NEAR(t.stretch_tip, y[meq.links[1].layout.modal.start], 1e-12);  // U_1(1) = 1
  for (size_t i = 1; i < est.scales.size(); ++i)
    EXPECT_LE(est.scales[i - 1].period, est.scales[i].period);
}

}  // namespace
}  // namespace tethys
