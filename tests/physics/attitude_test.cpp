// A rigid body tumbling through roll 90 deg integrates without trouble (its attitude is a
// quaternion), its output angles wrap as 3-2-1 angles do, and energy is conserved.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/run_series.hpp"
#include "tethys/orbit.hpp"

namespace tethys {
namespace {

TEST(Attitude, TumblingBodyPassesRollNinetyDegrees) {
  SystemSpec s;
  s.orbit.semi_major_axis = kEarthRadius + 500e3;
  s.orbit.first_link = FirstLinkMode::kFree;
  LinkSpec b;
  b.name = "body";
  b.rigid.mass = 1000.0;
  b.rigid.inertia_cm << 300, 20, -10, 20, 500, 15, -10, 15, 600;  // products of inertia
  b.initial.roll = 80.0 * kDegToRad;
  b.initial.roll_rate = 3.0 * kDegToRad;  // over the top after about 3 s, then tumbling
  b.initial.yaw_rate = 1.0 * kDegToRad;
  s.links = {b};
  const Model model = compile(s);
  SimulationSpec sim;
  sim.duration = 600.0;
  sim.output_interval = 0.05;
  sim.rtol = sim.atol = 1e-11;
  const VecX y0 = initialState(model);
  Workspace ws(model);
  double E0 = 0, Erel0 = 0, drift = 0, max_qnorm_error = 0, roll_max = -1e9;
  int pitch_jumps = 0;
  double prev_pitch = 0;
  bool first = true;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    computePositions(model, ws, t, y);
    computeVelocities(model, ws, y);
    const Invariants inv = computeInvariants(model, ws);
    if (first) E0 = inv.energy_deviation, Erel0 = std::abs(inv.energy_relative);
    drift = std::max(drift, std::abs(inv.energy_deviation - E0) / Erel0);
    const double* q = model.links[0].layout.attitude.of(y);
    max_qnorm_error =
        std::max(max_qnorm_error,
                 std::abs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1));
    const Mat3 L = localOrbitalFrame(model, ws, inv);
    const Vec3 a = angles321(L.transpose() * ws.link(0).attitude) * kRadToDeg;
    EXPECT_LE(std::abs(a[1]), 90.0);  // 3-2-1 roll stays in [-90, 90]
    roll_max = std::max(roll_max, a[1]);
    if (!first && std::abs(a[0] - prev_pitch) > 150.0) ++pitch_jumps;  // pitch and yaw flip by 180
    prev_pitch = a[0];
    first = false;
    return true;
  };
  const SimulationResult r = simulate(model, sim, y0, cb);
  std::printf("energy drift %.2e, |q| - 1 up to %.2e, max roll %.3f deg, pitch flips %d\n", drift,
              max_qnorm_error, roll_max, pitch_jumps);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GT(roll_max, 89.0);  // it went over the top
  EXPECT_GE(pitch_jumps, 1);
  // Drift relative to the energy of the motion about the centre of mass (the body's tumble,
  // 0.7 J): the orbital state's absolute error (atol x orbital speed x mass) sets a floor of a
  // few 1e-7 J.
  EXPECT_LE(drift, 1e-6);
  EXPECT_LE(max_qnorm_error, 1e-8);
}

}  // namespace
}  // namespace tethys
