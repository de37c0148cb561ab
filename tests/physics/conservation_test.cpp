// Invariants over one orbit at tight tolerance, damping off, constant lengths and offsets
// (docs/theory.md section 8). Drift is measured against the energy and angular momentum of the
// motion relative to the centre of mass, since the orbital totals would hide errors. E and H are
// measured by their deviations from the reference orbit's (Invariants:: energy_deviation): the
// totals (2.7e12 J, 4.7e15 kg m^2/s) are known only to a few ulps. The mass is constant here, so
// the deviations change exactly as E and H do.
#include <gtest/gtest.h>

#include "../support/paper_systems.hpp"
#include "tethys/invariants.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

struct Drift {
  double energy = 0, angmom = 0, jacobi = 0;
};

Drift runOneOrbit(SystemSpec spec, double eccentricity, double transverse_m = 0.5) {
  spec.orbit.eccentricity = eccentricity;
  spec.orbit.semi_major_axis = kEarthRadius + 289e3 + (eccentricity > 0 ? 300e3 : 0.0);
  for (auto& l : spec.links) {
    if (l.kind == LinkKind::kTether) l.tether.damping = 0.0;
    l.initial.pitch = 2 * kDegToRad;
    l.initial.roll = 1 * kDegToRad;
  }
  spec.links[1].initial.longitudinal_equilibrium = true;
  spec.links[1].initial.longitudinal_rate.assign(spec.links[1].tether.n_longitudinal, 0.0);
  spec.links[1].initial.longitudinal_rate[0] = 0.05;
  // All transverse modes excited (with several modes the quartic strain terms couple them).
  spec.links[1].initial.in_plane.assign(spec.links[1].tether.n_in_plane, transverse_m);
  spec.links[1].initial.out_of_plane.assign(spec.links[1].tether.n_out_of_plane, transverse_m);
  const Model model = compile(spec);
  const VecX y0 = initialState(model);
  SimulationSpec sim;
  sim.duration = model.orbit.period();
  sim.output_interval = sim.duration / 200;
  sim.rtol = 1e-11;
  sim.atol = 1e-11;
  Workspace ws(model);
  double E0 = 0, Erel0 = 0, J0 = 0;
  Vec3 H0, Hrel0;
  Drift d;
  const double n = model.orbit.meanMotion();
  SimulationCallbacks cb;
  bool first = true;
  cb.output = [&](double t, const double* y) {
    computePositions(model, ws, t, y);
    computeVelocities(model, ws, y);
    const Invariants inv = computeInvariants(model, ws);
    const double J = inv.energy_deviation - n * inv.angular_momentum_deviation.z();
    if (first) {
      E0 = inv.energy_deviation;
      H0 = inv.angular_momentum_deviation;
      Erel0 = std::abs(inv.energy_relative);
      Hrel0 = inv.angular_momentum_relative;
      J0 = J;
      first = false;
    }
    d.energy = std::max(d.energy, std::abs(inv.energy_deviation - E0) / Erel0);
    d.angmom = std::max(d.angmom, (inv.angular_momentum_deviation - H0).norm() / Hrel0.norm());
    d.jacobi = std::max(d.jacobi, std::abs(J - J0) / Erel0);
    return true;
  };
  const SimulationResult r = simulate(model, sim, y0, cb);
  EXPECT_TRUE(r.ok) << r.error;
  return d;
}

TEST(Conservation, FreePlatformCircularOrbit) {
  const Drift d = runOneOrbit(testing::stss3(20000.0, 1, FirstLinkMode::kFree), 0.0);
  std::printf("free circular: energy drift %.3e, angular momentum drift %.3e\n", d.energy,
              d.angmom);
  EXPECT_LE(d.energy, 1e-6);
  EXPECT_LE(d.angmom, 1e-6);
}

TEST(Conservation, FreePlatformEllipticOrbit) {
  const Drift d = runOneOrbit(testing::stss3(20000.0, 1, FirstLinkMode::kFree), 0.02);
  std::printf("free elliptic: energy drift %.3e, angular momentum drift %.3e\n", d.energy,
              d.angmom);
  EXPECT_LE(d.energy, 1e-6);
  EXPECT_LE(d.angmom, 1e-6);
}

TEST(Conservation, PinnedPlatformJacobiIntegral) {
  const Drift d = runOneOrbit(testing::stss3(20000.0, 1, FirstLinkMode::kPinned), 0.0);
  std::printf("pinned circular: Jacobi integral drift %.3e\n", d.jacobi);
  EXPECT_LE(d.jacobi, 1e-6);
}

// Three modes per direction, with 20 m transverse amplitudes so that the cubic and quartic
// couplings between modes (the A3 and A4 contractions of the strain gradient) carry weight: the
// gradient must be that of the strain energy the invariant uses. Measured: 2.8e-12 (the
// integration error at rtol 1e-11). Dropping one of the two quartic pairs from the gradient
// raises it to 3.7e-4; the bound is 1e-9.
TEST(Conservation, PinnedPlatformJacobiIntegralThreeModes) {
  const Drift d = runOneOrbit(testing::stss3(20000.0, 3, FirstLinkMode::kPinned), 0.0, 20.0);
  std::printf("pinned circular, 3 modes per direction: Jacobi integral drift %.3e\n", d.jacobi);
  EXPECT_LE(d.jacobi, 1e-9);
}

}  // namespace
}  // namespace tethys
