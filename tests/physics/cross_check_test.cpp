// Independent cross-check: the station case with a rigid tether (0 modes) against a lumped
// point-mass chain written here for the test only, in Cartesian coordinates: the platform's point
// follows the Kepler orbit, the tether is K beads of mass rho l / K joined by stiff springs
// (exact point gravity -mu r / |r|^3, no expansion), the subsatellite is a point mass at the end.
// tethys models the same system with point-like end bodies (tiny inertia, centre of mass at the
// joint, no offset) and a rigid rod. The two differ in the gravity model (eq. 17 is the
// expansion to second order in l/R = 3e-4) and in the chain's discretization and stretch (below
// 1e-4 here), so the tether's pitch and roll over one orbit must agree within 1e-3 of their
// amplitudes (measured: pitch 1.1e-3 deg of 3 deg, roll 3.6e-5 deg of 1.5 deg).
#include <arkode/arkode_erkstep.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>

#include "../support/paper_systems.hpp"
#include "../support/run_series.hpp"
#include "tethys/orbit.hpp"

namespace tethys {
namespace {

constexpr int kBeads = 12;          // tether beads (segment centres)
constexpr double kLength = 2000.0;  // [m]
constexpr double kStiffness = 2e5;  // [N] EA of the chain's springs: stiff, nearly rigid
constexpr double kRho = 4.9e-3, kTip = 500.0;

struct Chain {
  KeplerOrbit orbit;
  double seg = kLength / kBeads;
  // Point 0: platform (prescribed), points 1..K: beads at the segment centres, K+1: tip mass.
  std::vector<double> mass;
  std::vector<double> rest;  // spring rest lengths between consecutive points
};

int chainRhs(double t, N_Vector yv, N_Vector ydv, void* user) {
  const Chain& c = *static_cast<Chain*>(user);
  const int n = kBeads + 1;  // free points
  const double* y = N_VGetArrayPointer(yv);
  double* yd = N_VGetArrayPointer(ydv);
  const OrbitState o = c.orbit.at(t);
  auto pos = [&](int i) {
    return i == 0 ? o.r : Vec3(y[3 * (i - 1)], y[3 * (i - 1) + 1], y[3 * (i - 1) + 2]);
  };
  std::vector<Vec3> f(n + 1, Vec3::Zero());
  for (int i = 1; i <= n; ++i) {
    const Vec3 r = pos(i);
    f[i] += -c.orbit.mu() * c.mass[i] * r / std::pow(r.norm(), 3);
  }
  for (int i = 0; i < n; ++i) {  // spring between i and i + 1
    const Vec3 d = pos(i + 1) - pos(i);
    const double L = d.norm(), k = kStiffness / c.rest[i];
    const Vec3 F = k * (L - c.rest[i]) * d / L;
    f[i] += F;
    f[i + 1] -= F;
  }
  for (int i = 1; i <= n; ++i)
    for (int a = 0; a < 3; ++a) {
      yd[3 * (i - 1) + a] = y[3 * n + 3 * (i - 1) + a];
      yd[3 * n + 3 * (i - 1) + a] = f[i][a] / c.mass[i];
    }
  return 0;
}

TEST(CrossCheck, RigidTetherAgainstLumpedMassChain) {
  const double pitch0 = 3.0 * kDegToRad, roll0 = 1.5 * kDegToRad;
  // tethys: point-like bodies, rigid rod.
  SystemSpec s = testing::stss3(kLength, 0, FirstLinkMode::kPinned);
  s.links[0].rigid.inertia_cm = Vec3(1, 1, 1).asDiagonal();
  s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  s.links[2].rigid.inertia_cm = Vec3(1e-3, 1e-3, 1e-3).asDiagonal();
  s.links[2].rigid.center_of_mass.setZero();
  s.links[1].initial.pitch = pitch0;
  s.links[1].initial.roll = roll0;
  const Model model = compile(s);
  const double P = model.orbit.period();
  SimulationSpec sim;
  sim.duration = P;
  sim.output_interval = P / 100;
  sim.rtol = sim.atol = 1e-11;
  const auto ref = testing::runSeries(model, initialState(model), sim);
  ASSERT_TRUE(ref.result.ok) << ref.result.error;

  // The chain, started as the same rigid line rotating with the orbital frame (rate n, the
  // tethys initial state's rates relative to the orbital frame are zero), springs at rest.
  Chain c;
  c.orbit = model.orbit;
  c.mass.assign(kBeads + 2, kRho * c.seg);
  c.mass[0] = 90000.0;
  c.mass[kBeads + 1] = kTip;
  c.rest.assign(kBeads + 1, c.seg);
  c.rest[0] = c.rest[kBeads] = 0.5 * c.seg;
  const OrbitState o = c.orbit.at(0.0);
  const Vec3 e = rotation321(pitch0, roll0, 0.0).col(0);  // tether line in P (= orbital frame at 0)
  const Vec3 w(0, 0, o.r.cross(o.v).norm() / o.r.squaredNorm());
  const int nfree = kBeads + 1;
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(6 * nfree, ctx);
  double* yp = N_VGetArrayPointer(y);
  for (int i = 1; i <= nfree; ++i) {
    const double x = i <= kBeads ? (i - 0.5) * c.seg : kLength;
    const Vec3 r = x * e, v = w.cross(r);
    for (int a = 0; a < 3; ++a) {
      yp[3 * (i - 1) + a] = o.r[a] + r[a];
      yp[3 * nfree + 3 * (i - 1) + a] = o.v[a] + v[a];
    }
  }
  void* mem = ERKStepCreate(chainRhs, 0.0, y, ctx);
  ERKStepSetUserData(mem, &c);
  ERKStepSStolerances(mem, 1e-9, 1e-7);
  ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5);
  ERKStepSetMaxNumSteps(mem, 10000000);
  double max_dp = 0, max_dr = 0, t = 0;
  for (size_t k = 1; k < ref["time_s"].size(); ++k) {
    const double tout = ref["time_s"][k];
    ASSERT_GE(ERKStepEvolve(mem, tout, y, &t, ARK_NORMAL), 0);
    const OrbitState ok = c.orbit.at(tout);
    const Vec3 tip(yp[3 * kBeads], yp[3 * kBeads + 1], yp[3 * kBeads + 2]);
    const Vec3 d = tip - ok.r;
    Mat3 L;  // orbital frame of the platform's orbit (as tethys reports for a pinned link)
    L.col(0) = ok.r.normalized();
    L.col(2) = ok.r.cross(ok.v).normalized();
    L.col(1) = L.col(2).cross(L.col(0));
    const Vec3 dl = L.transpose() * d.normalized();
    const double pitch = std::atan2(dl.y(), dl.x()) * kRadToDeg,
                 roll = -std::asin(dl.z()) * kRadToDeg;
    max_dp = std::max(max_dp, std::abs(pitch - ref["tether.pitch_deg"][k]));
    max_dr = std::max(max_dr, std::abs(roll - ref["tether.roll_deg"][k]));
  }
  N_VDestroy(y);
  ERKStepFree(&mem);
  SUNContext_Free(&ctx);
  std::printf(
      "cross-check over one orbit (%d beads): max |pitch difference| %.3e deg (amplitude %.1f), "
      "max |roll difference| %.3e deg (amplitude %.1f)\n",
      kBeads, max_dp, pitch0 * kRadToDeg, max_dr, roll0 * kRadToDeg);
  EXPECT_LE(max_dp, 1e-3 * pitch0 * kRadToDeg);
  EXPECT_LE(max_dr, 1e-3 * roll0 * kRadToDeg);
}

}  // namespace
}  // namespace tethys
