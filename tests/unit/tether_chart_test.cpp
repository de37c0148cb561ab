// A tether's change of chart (docs/theory.md 3.6, T 64-T 66) is a change of coordinates only:
// at the same state every point of the system keeps its position and velocity, and the
// dynamics its accelerations and joint forces. Random chains (with every link kind, modes,
// deployment and moving offsets) at random states in random charts, each tether moved to the
// chart of its present frame, evaluated before and after.
#include <gtest/gtest.h>

#include <random>

#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "chain/workspace.hpp"
#include "mechanics/tether_chart.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/invariants.hpp"

namespace tethys {
namespace {

// A random chart for every tether: a rotation of up to pi about a random axis.
void randomCharts(const Model& model, std::mt19937& rng, VecX& y) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const LinkModel& lm : model.links)
    if (lm.isTether()) {
      Vec3 axis = testing::drawVec3([&] { return u(rng); });
      Vec3::Map(lm.layout.chart.of(y.data())) = kPi * u(rng) * axis.normalized();
    }
}

double relativeDifference(const VecX& a, const VecX& b) {
  return (a - b).norm() / std::max(1.0, std::max(a.norm(), b.norm()));
}

// Everything physical an evaluation gives: every link's origin, its velocity and frame, the
// joint forces, the links' accelerations of their origins and a body's angular acceleration.
struct Physical {
  VecX positions, velocities, frames, joint_forces, accelerations;
  Invariants invariants;
};

Physical evaluate(const Model& model, const VecX& y, double t) {
  Workspace ws(model);
  VecX ydot(model.stateSize());
  EXPECT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot.data()));
  const int n = model.numLinks();
  Physical p;
  p.positions.resize(3 * n);
  p.velocities.resize(3 * n);
  p.frames.resize(9 * n);
  p.joint_forces.resize(3 * n);
  p.accelerations.resize(6 * n);
  for (int k = 0; k < n; ++k) {
    const LinkCache& c = ws.data().links[k];
    p.positions.segment<3>(3 * k) = c.D_rel;
    p.velocities.segment<3>(3 * k) = c.Ddot_rel;
    p.frames.segment<9>(9 * k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(c.T.data());
    p.joint_forces.segment<3>(3 * k) = c.lambda;
    p.accelerations.segment<3>(6 * k) = c.vdot.head<3>();
    p.accelerations.segment<3>(6 * k + 3) =
        model.links[k].isTether() ? Vec3::Zero() : Vec3(c.vdot.segment<3>(3));
  }
  p.invariants = computeInvariants(model, ws);
  return p;
}

void checkSwitch(int modes_each, unsigned seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 20; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 1 + static_cast<int>(rng() % 6);
    opt.pinned = trial % 2 == 0;
    opt.modes_each = modes_each;
    const Model model = compile(testing::randomChain(rng, opt));
    VecX y = testing::randomState(model, rng);
    randomCharts(model, rng, y);
    const double t = 37.5;
    const Physical before = evaluate(model, y, t);
    VecX y_new = y;
    for (const LinkModel& lm : model.links)
      if (lm.isTether()) {
        const double dropped = detail::switchTetherChart(lm, y_new.data());
        EXPECT_EQ(dropped, 0.0);  // the same mode counts in-plane and out-of-plane
        EXPECT_EQ(lm.layout.attitude.of(y_new.data())[0], 0.0);
        EXPECT_EQ(lm.layout.attitude.of(y_new.data())[1], 0.0);
      }
    const Physical after = evaluate(model, y_new, t);
    const std::string where =
        "trial " + std::to_string(trial) + ", " + std::to_string(model.numLinks()) + " links";
    // Kinematics: to the rounding of a rotation vector's round trip.
    EXPECT_LT(relativeDifference(before.positions, after.positions), 1e-13) << where;
    EXPECT_LT(relativeDifference(before.velocities, after.velocities), 1e-13) << where;
    EXPECT_LT(relativeDifference(before.frames, after.frames), 1e-13) << where;
    // Dynamics: the order-N solve's rounding (chain_solve_test's 1e-9 bound).
    EXPECT_LT(relativeDifference(before.joint_forces, after.joint_forces), 1e-9) << where;
    EXPECT_LT(relativeDifference(before.accelerations, after.accelerations), 1e-9) << where;
    const Invariants &a = before.invariants, &b = after.invariants;
    EXPECT_NEAR(a.kinetic, b.kinetic, 1e-12 * std::abs(a.kinetic)) << where;
    EXPECT_NEAR(a.gravity, b.gravity, 1e-12 * std::abs(a.gravity)) << where;
    EXPECT_NEAR(a.strain, b.strain, 1e-12 * std::max(1.0, std::abs(a.strain))) << where;
    EXPECT_LT((a.angular_momentum - b.angular_momentum).norm(), 1e-12 * a.angular_momentum.norm())
        << where;
  }
}

TEST(TetherChart, SwitchKeepsTheSystemTwoModes) {
  checkSwitch(2, 11);
}
TEST(TetherChart, SwitchKeepsTheSystemOneMode) {
  checkSwitch(1, 12);
}
TEST(TetherChart, SwitchKeepsTheSystemThreeModes) {
  checkSwitch(3, 13);
}

// With fewer out-of-plane than in-plane modes, the spin's share of the unpaired in-plane modes'
// velocity (out of the plane) has no coordinate in the new frame: it is dropped, and what is
// returned is its kinetic energy per unit mass, 1/2 (sin(beta) alphadot)^2 sum delta_y,j^2
// (T 66, with int V_j V_k = delta_jk).
TEST(TetherChart, UnpairedModesReportWhatTheyDrop) {
  SystemSpec spec = testing::stss3(1000.0, 1, FirstLinkMode::kPinned);
  spec.links[1].tether.n_in_plane = 2;  // one unpaired in-plane mode
  const Model model = compile(spec);
  VecX y = initialState(model);
  const LinkModel& lm = model.links[1];
  const ModalIntegrals& mi = lm.tether.modal();
  double* q = lm.layout.attitude.of(y.data());
  double* r = lm.layout.angular_rate.of(y.data());
  q[1] = 1.2;   // [rad] roll
  r[0] = 0.01;  // [rad/s] pitch rate
  lm.layout.modal.of(y.data())[mi.modeY(0)] = 0.3;
  lm.layout.modal.of(y.data())[mi.modeY(1)] = 0.2;  // unpaired
  lm.layout.modal.of(y.data())[mi.modeZ(0)] = 0.1;
  const double spin = std::sin(1.2) * 0.01;
  const double dropped = detail::switchTetherChart(lm, y.data());
  EXPECT_NEAR(dropped, 0.5 * spin * spin * 0.2 * 0.2, 1e-18);
  // The paired modes take the spin: ydot += spin z, zdot -= spin y.
  EXPECT_NEAR(lm.layout.modal_rate.of(y.data())[mi.modeY(0)], spin * 0.1, 1e-15);
  EXPECT_NEAR(lm.layout.modal_rate.of(y.data())[mi.modeZ(0)], -spin * 0.3, 1e-15);
  EXPECT_NEAR(lm.layout.angular_rate.of(y.data())[0], std::cos(1.2) * 0.01, 1e-15);
}

}  // namespace
}  // namespace tethys
