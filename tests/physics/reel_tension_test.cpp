// A reel under tension control (docs/theory.md 5.2): l is a free coordinate whose acceleration
// comes from the l equation (T 15) with the reel's brake force (T 23). Checked against the
// rate-mode solve it inverts (which takes lddot as known and reports f_l), the static tension
// that holds it, the free-fall deployment, and the invariants: mass and angular momentum
// conserved with a free platform and the energy balance closed by the reel's power.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include "../support/invariant_record.hpp"
#include "../support/paper_systems.hpp"
#include "../support/reduced_dumbbell.hpp"
#include "../support/spectra.hpp"
#include "chain/length_equation.hpp"
#include "tethys/errors.hpp"
#include "tethys/invariants.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

// The station with a 1 km tether reeled from it (rate or tension mode), taut.
SystemSpec reeledStation(ReelMode mode, double initial_rate, FirstLinkMode first, int modes = 1) {
  SystemSpec s = testing::stss3(1000.0, modes, first);
  ReelSpec& reel = s.links[1].tether.reel;
  reel.mode = mode;
  reel.initial_rate = initial_rate;
  reel.max_length = 3000.0;
  reel.min_length = 100.0;
  reel.servo_time_constant = 20.0;
  reel.max_rate = 5.0;
  reel.max_accel = 1.0;
  s.links[1].initial.longitudinal_equilibrium = true;
  return s;
}

// A state with the tether swinging, stretched and reeling at ldot.
VecX swingingState(const Model& model, double l, double ldot, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VecX y = initialState(model);
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    if (!lm.isTether()) continue;
    const LinkLayout& L = lm.layout;
    for (int i = 0; i < L.modal.size; ++i) y[L.modal.start + i] += (i == 0 ? 0.3 : 0.5) * u(rng);
    for (int i = 0; i < L.modal_rate.size; ++i) y[L.modal_rate.start + i] = 0.01 * u(rng);
    y[L.angular_rate.start] += 1e-4 * u(rng);
    y[L.angular_rate.start + 1] = 1e-4 * u(rng);
    *L.reel_length.of(y.data()) = l * (1.0 + 0.1 * u(rng));
    *L.reel_rate.of(y.data()) = ldot * (1.0 + 0.1 * u(rng));
  }
  return y;
}

// The rate-mode solve takes lddot as known (a command ldot + tau lddot through the servo) and
// gives the l equation's f_l; the tension-mode solve with the brake force -f_l must return that
// lddot and the same state derivative. Both reels of a five-body chain at once (the m x m path)
// and a lone reel, with several modes per direction.
TEST(ReelTension, InvertsTheRateModeSolve) {
  std::mt19937 rng(7);
  for (const bool five : {false, true}) {
    for (const int modes : {1, 2}) {
      SystemSpec rate = five ? testing::stss3(1000.0, modes, FirstLinkMode::kFree)
                             : reeledStation(ReelMode::kRate, 0.5, FirstLinkMode::kPinned, modes);
      if (five) {  // station - tether - body - tether - body
        LinkSpec body = rate.links[2];
        body.name = "second";
        LinkSpec tether2 = rate.links[1];
        tether2.name = "tether2";
        rate.links.push_back(tether2);
        rate.links.push_back(body);
      }
      for (LinkSpec& l : rate.links) {
        if (l.kind != LinkKind::kTether) continue;
        ReelSpec& reel = l.tether.reel;
        reel.mode = ReelMode::kRate;
        reel.max_length = 3000.0;
        reel.min_length = 100.0;
        reel.servo_time_constant = 2.0;
        reel.max_rate = 5.0;
        reel.max_accel = 1.0;
        reel.initial_rate = 0.5;
      }
      SystemSpec tension = rate;
      for (LinkSpec& l : tension.links) {
        if (l.kind != LinkKind::kTether) continue;
        l.tether.reel.mode = ReelMode::kTension;
        l.tether.reel.min_tension = -1e4;  // the motor may drive the pay-out here
      }
      const Model mr = compile(rate), mt = compile(tension);
      ASSERT_EQ(mr.stateSize(), mt.stateSize());
      for (int trial = 0; trial < 3; ++trial) {
        const VecX y = swingingState(mr, 1200.0, 0.5, rng);
        const double t = 50.0;
        // Rate mode with chosen accelerations.
        std::vector<double> lddot(mr.numLinks(), 0.0);
        for (int k = 1; k < mr.numLinks(); k += 2) lddot[k] = 0.02 * (k + 1) * (trial - 1.0);
        const ControlFunction servo = [&](double, const Model& m, const Workspace& ws,
                                          std::vector<ActuatorCommand>& c) {
          for (int k = 1; k < m.numLinks(); k += 2)
            c[k].reel_rate = ws.link(k).length_rate + 2.0 * lddot[k];
        };
        Workspace wr(mr, {}, servo);
        VecX dr(mr.stateSize()), dt(mt.stateSize());
        ASSERT_TRUE(evaluateDerivative(mr, wr, t, y.data(), dr.data()));
        std::vector<double> brake(mr.numLinks(), 0.0);
        for (int k = 1; k < mr.numLinks(); k += 2) brake[k] = -detail::lengthForce(mr, wr, k);
        const ControlFunction force = [&](double, const Model& m, const Workspace&,
                                          std::vector<ActuatorCommand>& c) {
          for (int k = 1; k < m.numLinks(); k += 2) c[k].reel_force = brake[k];
        };
        Workspace wt(mt, {}, force);
        ASSERT_TRUE(evaluateDerivative(mt, wt, t, y.data(), dt.data()));
        double scale = 0.0;
        for (int i = 0; i < dr.size(); ++i) scale = std::max(scale, std::abs(dr[i]));
        for (int k = 1; k < mr.numLinks(); k += 2) {
          EXPECT_NEAR(*mt.links[k].layout.reel_rate.of(dt.data()), lddot[k], 1e-9)
              << "link " << k << " modes " << modes;
          EXPECT_NEAR(detail::lengthForce(mt, wt, k), -brake[k], 1e-7 * (1.0 + std::abs(brake[k])));
        }
        // f_l is a sum of terms of rho |Rdot(0)|^2 ~ 3e5 N that cancel to a few N (T 15), so it
        // carries ~1e-10 N of rounding; over the reel's effective inertia (1.6 kg for an elastic
        // tether, whose stretch takes up a change of l) that is 6e-11 m/s^2 on lddot and on
        // the accelerations coupled to it.
        for (int i = 0; i < dr.size(); ++i)
          EXPECT_NEAR(dt[i], dr[i], 1e-9 * std::abs(dr[i]) + 2e-10) << "state index " << i;
      }
    }
  }
}

// Held by its static tension (f_l at rest, from the rate-mode solve), the tension-controlled
// tether keeps its length; with zero brake force (free pay-out) the subsatellite falls out along
// the local vertical as the reduced model says (within 1 %).
TEST(ReelTension, StaticTensionHoldsAndZeroTensionIsTheDumbbellsFreeFall) {
  const double l0 = 1000.0, duration = 1000.0;
  const Model mr = compile(testing::reeledDumbbell(ReelMode::kRate, l0));
  Workspace wr(mr);
  const VecX y0 = initialState(mr);
  VecX d(mr.stateSize());
  ASSERT_TRUE(evaluateDerivative(mr, wr, 0.0, y0.data(), d.data()));
  const double hold = -detail::lengthForce(mr, wr, 1);
  const double n = mr.orbit.meanMotion();
  // The tip's static tension m [n^2 (r + l) - mu / (r + l)^2] (= 3 m n^2 l (1 - l / r)) and
  // the tether's own gravity-gradient load 3 n^2 rho l^2 / 2 (2e-5 N).
  const double r0 = mr.orbit.semiMajorAxis() + l0;
  const double static_tension =
      500.0 * (n * n * r0 - mr.orbit.mu() / (r0 * r0)) + 1.5 * n * n * 1e-5 * l0 * l0;
  EXPECT_NEAR(hold, static_tension, 1e-6 * hold);
  for (const double brake : {hold, 0.0}) {
    const ControlFunction law = [brake](double, const Model&, const Workspace&,
                                        std::vector<ActuatorCommand>& c) {
      c[1].reel_force = brake;
    };
    const testing::TethysPlanar r =
        testing::tethysRun(testing::reeledDumbbell(ReelMode::kTension, l0), duration, law);
    ASSERT_TRUE(r.ok) << r.error;
    const testing::Planar p =
        testing::planarRun({l0, 0.0, 0.0, 0.0}, n, 500.0, duration,
                           [brake](const testing::Planar&, double) { return brake; });
    std::printf("brake %.6g N: l - l0 = %.6g m (reduced model %.6g m), pitch %.5g (%.5g) rad\n",
                brake, r.end.l - l0, p.l - l0, r.end.theta, p.theta);
    if (brake > 0.0) {
      EXPECT_LT(std::abs(r.end.l - l0), 1e-6 * l0);
    } else {
      EXPECT_NEAR(r.end.l, p.l, 0.01 * (p.l - l0));
      EXPECT_NEAR(r.end.theta, p.theta, 0.01 * std::abs(p.theta));
    }
  }
}

// The station's reel at ldot driven by a motor (r = 0.2 m, tau_max = 1 N m, P_max = 2 W,
// J = 0.8 kg m^2, c_g = 0.04 N m s/rad, tau_c = 0.02 N m, no-load speed omega_0 [rad/s]), and the
// plain reel of its hardware (m_s = 20 kg, c = 1 N s/m, F_c = 0.1 N, a wide force range).
std::pair<SystemSpec, SystemSpec> motorAndItsReel(double ldot, double no_load_speed) {
  SystemSpec plain = reeledStation(ReelMode::kTension, ldot, FirstLinkMode::kFree);
  SystemSpec motor = plain;
  ReelSpec& pr = plain.links[1].tether.reel;
  pr.spool_mass = 20.0;
  pr.viscous = 1.0;
  pr.coulomb = 0.1;
  pr.min_tension = -1e3;
  pr.max_tension = 1e3;
  ReelMotor& m = motor.links[1].tether.reel.motor;
  m = {true, 0.2, 1.0, 2.0, 0.8, 0.04, 0.02};
  m.no_load_speed = no_load_speed;
  return {plain, motor};
}

// A motor on the spool (T 82) is the tension reel of its hardware: radius r = 0.2 m, inertia
// J = 0.8 kg m^2, gear friction c_g = 0.04 N m s/rad and tau_c = 0.02 N m give exactly the
// derivative of a reel with m_s = J / r^2 = 20 kg, c = c_g / r^2 = 1 N s/m and F_c = tau_c / r =
// 0.1 N under the same command; a command of +-100 N is applied at the torque limit tau_max / r =
// 5 N, or where the power limit P_max / |ldot| (2 W) is lower, at it (3.81 N at the state's
// 0.525 m/s), either way.
TEST(ReelTension, AMotorIsTheSpoolOfItsHardwareWithinItsLimits) {
  std::mt19937 rng(7);
  for (const double ldot : {0.1, 0.5, -0.5}) {
    const auto [plain, motor] = motorAndItsReel(ldot, ReelMotor().no_load_speed);
    const Model plain_model = compile(plain), motor_model = compile(motor);
    const VecX y = swingingState(plain_model, 1000.0, ldot, rng);
    const double rate = *plain_model.links[1].layout.reel_rate.of(y.data());
    const double limit = std::min(5.0, 2.0 / std::abs(rate));
    for (const double command : {1.5, 100.0, -100.0}) {
      auto with = [](double f) {
        return [f](double, const Model&, const Workspace&, std::vector<ActuatorCommand>& c) {
          c[1].reel_force = f;
        };
      };
      const double applied = std::clamp(command, -limit, limit);
      Workspace wm(motor_model, {}, with(command)), wp(plain_model, {}, with(applied));
      VecX dm(y.size()), dp(y.size());
      ASSERT_TRUE(evaluateDerivative(motor_model, wm, 0.0, y.data(), dm.data()));
      ASSERT_TRUE(evaluateDerivative(plain_model, wp, 0.0, y.data(), dp.data()));
      const double diff = (dm - dp).cwiseAbs().maxCoeff() / dp.cwiseAbs().maxCoeff();
      std::printf("ldot %.3f m/s, command %g N: applied %.4g N, derivative off by %.2e\n", rate,
                  command, applied, diff);
      EXPECT_LT(diff, 1e-14);
    }
  }
}

// The same motor with a no-load speed omega_0 = 5 rad/s (T 82a: 1 m/s at the spool's 0.2 m):
// driving the tether its own way it has tau_max (1 - |ldot| / (omega_0 r)) / r at most (2.5 N at
// +-0.5 m/s, where its 2 W would allow 4 N; none at 1.2 m/s), braking it has its power limit
// (4 N at 0.5 m/s, 1.67 N at 1.2 m/s): the derivative is the plain reel's under the force so
// clipped, commanded +-100 N, paying out (a driving force below 0) and reeling in (above 0).
TEST(ReelTension, AMotorDrivesAlongItsTorqueSpeedLine) {
  std::mt19937 rng(11);
  for (const double ldot : {0.5, -0.5, 1.2}) {
    const auto [plain, motor] = motorAndItsReel(ldot, 5.0);
    const Model plain_model = compile(plain), motor_model = compile(motor);
    VecX y = swingingState(plain_model, 1000.0, ldot, rng);
    *plain_model.links[1].layout.reel_rate.of(y.data()) = ldot;  // (exactly)
    const double braking = std::min(5.0, 2.0 / std::abs(ldot));
    const double driving = std::min(braking, std::max(5.0 * (1.0 - std::abs(ldot) / 1.0), 0.0));
    for (const double command : {100.0, -100.0}) {
      auto with = [](double f) {
        return [f](double, const Model&, const Workspace&, std::vector<ActuatorCommand>& c) {
          c[1].reel_force = f;
        };
      };
      // (paying out a force below 0 drives it, reeling in one above 0)
      const bool drives = (command < 0.0) == (ldot > 0.0);
      const double applied = (command > 0.0 ? 1.0 : -1.0) * (drives ? driving : braking);
      Workspace wm(motor_model, {}, with(command)), wp(plain_model, {}, with(applied));
      VecX dm(y.size()), dp(y.size());
      ASSERT_TRUE(evaluateDerivative(motor_model, wm, 0.0, y.data(), dm.data()));
      ASSERT_TRUE(evaluateDerivative(plain_model, wp, 0.0, y.data(), dp.data()));
      const double diff = (dm - dp).cwiseAbs().maxCoeff() / dp.cwiseAbs().maxCoeff();
      std::printf("ldot %.2f m/s, command %g N: applied %.4g N (%s), derivative off by %.2e\n",
                  ldot, command, applied, drives ? "driving" : "braking", diff);
      EXPECT_EQ(wm.data().links[1].tether.reel_force_command, applied);
      EXPECT_LT(diff, 1e-14);
    }
  }
}

// The linear tension law (T 24) keeps a 1 km dumbbell at l_c; started with 1 deg of pitch, its
// libration follows the linearised closed loop, the quartic of T 28, whose roots in units of n
// are for (k_l, k_r, k_p) = (4, 2, 1): -0.756 +- 2.500 i and -0.244 +- 0.616 i. The run's length
// and pitch match the linear response (modal solution of the same 4 x 4 system) to 2 % of the
// initial pitch over two orbits, above the deployer and hanging below it (pitch 180 deg + 1 deg:
// the law reads the pitch from the nearest vertical, T 24a). The linear model takes the
// gravity-gradient tension as 3 m n^2 l; at a finite orbit radius r it is 3 m n^2 l (1 -+ l / r)
// (above, below), which moves the law's equilibrium by x_eq = -+3 (l_c / r) / (k_l - 3) (-+0.45 m
// here, T 28, T 24a): the response is about it.
TEST(ReelTension, LinearTensionLawFollowsItsCharacteristicEquationAboveAndBelow) {
  for (const bool below : {false, true}) {
    const double l0 = 1000.0, theta0 = 1.0 * kDegToRad, side = below ? -1.0 : 1.0;
    SystemSpec s = testing::reeledDumbbell(ReelMode::kTension, l0);
    s.links[1].initial.pitch = theta0 + (below ? kPi : 0.0);
    LinearTensionLaw& law = s.links[1].tether.reel.law.linear_tension;
    s.links[1].tether.reel.law.kind = ReelLawKind::kLinearTension;
    law.commanded_length = Profile::constant(l0);
    law.length_gain = 4.0;
    law.rate_gain = 2.0;
    law.pitch_gain = 1.0;
    const Model model = compile(s);
    const double n = model.orbit.meanMotion();
    // State (x = dl / l_c, x', theta, theta') in tau = n t.
    Eigen::Matrix4d A;
    A << 0, 1, 0, 0, -(law.length_gain - 3.0), -law.rate_gain, -law.pitch_gain, 2.0, 0, 0, 0, 1, 0,
        -2.0, -3.0, 0;
    const double x_eq = -side * 3.0 * (l0 / model.orbit.semiMajorAxis()) / (law.length_gain - 3.0);
    const testing::LinearResponse response(A, Eigen::Vector4d(-x_eq, 0.0, theta0, 0.0));
    auto linear = [&](double t) {
      return Eigen::Vector4d(response.at(n * t) + Eigen::Vector4d(x_eq, 0, 0, 0));
    };
    for (int i = 0; i < 4; ++i)
      std::printf("closed-loop root %d: %.4f %+.4f i (n)\n", i, response.roots()[i].real(),
                  response.roots()[i].imag());
    SimulationSpec sim;
    sim.duration = 2.0 * model.orbit.period();
    sim.output_interval = 100.0;
    sim.rtol = sim.atol = 1e-10;
    Workspace ws(model);
    double worst_theta = 0.0, worst_l = 0.0;
    SimulationCallbacks cb;
    cb.output = [&](double t, const double* y) {
      VecX d(model.stateSize());
      evaluateDerivative(model, ws, t, y, d.data());
      const Eigen::Vector4d lin = linear(t);
      const double theta = std::remainder(libration(ws.link(1), ws.referenceOrbit()).pitch, kPi);
      worst_theta = std::max(worst_theta, std::abs(theta - lin[2]));
      worst_l = std::max(worst_l, std::abs((ws.link(1).length - l0) / l0 - lin[0]));
      return true;
    };
    const SimulationResult r = simulate(model, sim, initialState(model), cb);
    ASSERT_TRUE(r.ok) << r.error;
    std::printf(
        "%s: largest difference from the linear closed loop: pitch %.3g of theta0, length "
        "%.3g of theta0 l_c\n",
        below ? "below" : "above", worst_theta / theta0, worst_l / theta0);
    EXPECT_LT(worst_theta, 0.02 * theta0);
    EXPECT_LT(worst_l, 0.02 * theta0);
  }
}

// Retrieval from 1 km to 200 m under the linear tension law with a commanded length that
// falls exponentially over 1.5 orbits, against the reduced planar model under the same law:
// length and pitch within 1 % after 2 orbits.
TEST(ReelTension, LinearTensionLawRetrievalIsTheReducedModels) {
  const double l0 = 1000.0, lf = 200.0;
  SystemSpec s = testing::reeledDumbbell(ReelMode::kTension, l0);
  s.links[1].tether.reel.law.kind = ReelLawKind::kLinearTension;
  LinearTensionLaw& law = s.links[1].tether.reel.law.linear_tension;
  law.commanded_length = Profile::constant(l0);
  const Model probe = compile(s);
  const double n = probe.orbit.meanMotion(), period = probe.orbit.period();
  law.commanded_length = Profile::exponential(l0, lf, 1.5 * period);
  law.length_gain = 4.0;
  law.rate_gain = 2.0;
  law.pitch_gain = 1.0;
  const double duration = 2.0 * period;
  const testing::TethysPlanar r = testing::tethysRun(s, duration);
  ASSERT_TRUE(r.ok) << r.error;
  const Profile lc = law.commanded_length;
  const testing::Planar p = testing::planarRun(
      {l0, 0.0, 0.0, 0.0}, n, 500.0, duration, [&](const testing::Planar& x, double t) {
        const double c = lc(t).value;
        return 500.0 * n * n * (3.0 * c + 4.0 * (x.l - c) + 2.0 * x.ldot / n + c * x.theta);
      });
  std::printf("retrieval: l %.6g m (reduced model %.6g), pitch %.5g (%.5g) rad\n", r.end.l, p.l,
              r.end.theta, p.theta);
  EXPECT_NEAR(r.end.l, p.l, 0.01 * p.l);
  EXPECT_NEAR(r.end.theta, p.theta, 0.01 * std::abs(p.theta) + 1e-4);
}

// Deployment under the linear tension law with a free platform: mass and angular momentum are
// conserved and the energy changes by the reel's work int f_l ldot dt (Simpson over 0.1 s
// outputs).
TEST(ReelTension, TensionLawDeploymentConservesAndBalancesEnergy) {
  SystemSpec s = reeledStation(ReelMode::kTension, 0.5, FirstLinkMode::kFree);
  s.links[1].tether.damping = 0.0;
  s.links[1].initial.pitch = 2 * kDegToRad;
  ReelSpec& reel = s.links[1].tether.reel;
  reel.spool_mass = 50.0;
  reel.viscous = 5.0;
  reel.law.kind = ReelLawKind::kLinearTension;
  reel.law.linear_tension.commanded_length = Profile::constant(1500.0);
  reel.law.linear_tension.length_gain = 4.0;
  reel.law.linear_tension.rate_gain = 3.0;
  const Model model = compile(s);
  SimulationSpec sim;
  sim.duration = 600.0;
  sim.output_interval = 0.02;  // the l-stretch mode has a 5.7 s period with the spool
  sim.rtol = sim.atol = 1e-11;
  testing::InvariantRecord rec;
  double l_end = 0.0;
  const SimulationResult r = testing::recordRun(
      model, sim, rec, {}, [&](const Workspace& ws, const double*) { l_end = ws.link(1).length; });
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GT(l_end, 1030.0);  // it deploys towards l_c on the orbital time scale (1/n = 860 s)
  EXPECT_LT(rec.mass_change, 1e-14);
  EXPECT_LT(rec.angmom_drift, 1e-7);
  const testing::InvariantRecord::Balance b = rec.balance(sim.output_interval);
  std::printf("l(600 s) = %.6g m; reel work %.6g J (scale %.4g J), balance residual %.3g J\n",
              l_end, b.work, b.scale, b.residual);
  EXPECT_GT(std::abs(b.work), 1.0);
  EXPECT_LT(b.residual, 1e-6 * b.scale);
}

// The energy balance to 1e-9 of the work of every controlled drive: the tension reel, the rate
// reel and the attachment drive, each on BICEPS (two 200 kg bodies, 1 km of 3 kg/km tether)
// pinned to its circular orbit, whose balance is that of the Jacobi integral E - n H_z. The
// reels deploy under the tension law towards 1.5 km for 5000 s and under the exponential rate
// law for 2500 s; the drive damps a 6 deg pitch and 4 deg roll for 2500 s, on a platform whose
// inertia (x 1e6) holds its attitude against the moved attachment. Simpson over 0.02 s outputs
// (the l-stretch mode's period is about 4 s), rtol 1e-12. The floor is measured too: the same
// system with its drive held, whose Jacobi integral is conserved; it must lie an order of
// magnitude below 1e-9 of the work, or the bound would be the floor's. (With a free first link
// the floor is 30 times higher, 9e-8 J, the random walk of the rounding of the system's velocity
// relative to the reference orbit, times m v_orbit: the free-link tests above bound the balance
// against the work's scale.)
TEST(ReelTension, EnergyBalanceClosesToE9OfTheWork) {
  enum class Drive { kTension, kRate, kOffset };
  for (const Drive drive : {Drive::kTension, Drive::kRate, Drive::kOffset}) {
    SystemSpec s = testing::biceps(1000.0, 1, FirstLinkMode::kPinned);
    s.links[1].tether.damping = 0.0;
    s.links[1].tether.length = Profile::constant(1000.0);
    s.links[1].initial.longitudinal_equilibrium = true;
    for (LinkSpec& l : s.links) l.initial.pitch = 2.0 * kDegToRad;
    ReelSpec& reel = s.links[1].tether.reel;
    reel.initial_rate = 0.5;
    reel.max_length = 3000.0;
    reel.min_length = 100.0;
    SimulationSpec sim;
    sim.duration = 2500.0;
    sim.output_interval = 0.02;
    sim.rtol = sim.atol = 1e-12;
    const char* name = "";
    if (drive == Drive::kTension) {
      name = "tension reel";
      reel.mode = ReelMode::kTension;
      reel.spool_mass = 20.0;
      reel.viscous = 2.0;
      reel.law.kind = ReelLawKind::kLinearTension;
      reel.law.linear_tension.commanded_length = Profile::constant(1500.0);
      reel.law.linear_tension.length_gain = 4.0;
      reel.law.linear_tension.rate_gain = 3.0;
      sim.duration = 5000.0;
    } else if (drive == Drive::kRate) {
      name = "rate reel";
      reel.mode = ReelMode::kRate;
      reel.servo_time_constant = 20.0;
      reel.max_rate = 5.0;
      reel.max_accel = 0.01;
      reel.law.kind = ReelLawKind::kExponentialRate;
      reel.law.exponential = {-0.1, 3000.0, 0.5, 1.0};  // deploys towards 3 km
    } else {
      name = "attachment drive";
      s.links[0].rigid.inertia_cm *= 1e6;
      s.links[1].initial.pitch = 6.0 * kDegToRad;
      s.links[1].initial.roll = 4.0 * kDegToRad;
      OffsetControlSpec& oc = s.links[1].offset_control;
      oc.enabled = true;
      oc.servo_time_constant = 20.0;
      oc.max_rate = 0.1;
      oc.max_accel = 1e-3;
      oc.stroke = Vec3(150.0, 20.0, 20.0);
      oc.law.kind = OffsetLawKind::kLibrationPD;
      oc.law.libration.pitch_rate_gain = 2000.0;
      oc.law.libration.roll_rate_gain = 2000.0;
    }
    // The drive's law along the tether: the attachment moves out 150 m against the tension (the
    // libration law keeps the across-track commands).
    const ControlFunction stroke = [](double, const Model&, const Workspace&,
                                      std::vector<ActuatorCommand>& commands) {
      commands[1].offset_B.x() += 150.0;
    };
    auto run = [&](const SystemSpec& spec, testing::InvariantRecord& rec) {
      const Model model = compile(spec);
      EXPECT_EQ(energyCheck(model), EnergyCheck::kJacobiBalance);
      const bool drive_on = model.links[1].controlledOffset();
      const SimulationResult r =
          testing::recordRun(model, sim, rec, drive_on ? stroke : ControlFunction());
      EXPECT_TRUE(r.ok) << r.error;
      return rec.balance(sim.output_interval);
    };
    testing::InvariantRecord rec, held_rec;
    const testing::InvariantRecord::Balance b = run(s, rec);
    SystemSpec held = s;
    held.links[1].tether.reel = ReelSpec();  // the drive held: the Jacobi integral is conserved
    held.links[1].offset_control = OffsetControlSpec();
    held.links[1].tether.damping = 1e-300;  // (so that the check stays the balance)
    const double floor = run(held, held_rec).residual;
    std::printf(
        "%s: work %.6g J, balance residual %.3g J (%.2e of the work); the floor with the drive "
        "held %.3g J\n",
        name, b.work, b.residual, b.residual / std::abs(b.work), floor);
    EXPECT_LT(floor, 0.1 * 1e-9 * std::abs(b.work)) << name;
    EXPECT_LT(b.residual, 1e-9 * std::abs(b.work)) << name;
    EXPECT_LT(rec.mass_change, 1e-14) << name;
  }
}

}  // namespace
}  // namespace tethys
