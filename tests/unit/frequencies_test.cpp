// Small oscillations in a circular orbit against analytic frequencies (within 1 %).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_systems.hpp"
#include "../support/run_series.hpp"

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
  SystemSpec s;
  s.orbit.semi_major_axis = kEarthRadius + 500e3;
  s.orbit.first_link = FirstLinkMode::kFree;
  LinkSpec b;
  b.name = "body";
  b.rigid.mass = 1000.0;
  b.rigid.inertia_cm = Vec3(100.0, 300.0, 350.0).asDiagonal();
  b.initial.pitch = 1.0 * kDegToRad;
  s.links = {b};
  const Model model = compile(s);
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
    const double delta = y[model.links[1].pos_offset + 2];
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

}  // namespace
}  // namespace tethys
