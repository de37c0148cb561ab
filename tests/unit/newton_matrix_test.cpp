// The implicit integrators' Newton matrix (docs/theory.md 14): the elastic Jacobians against
// difference quotients of the elastic forces, the order-N solve against the same matrix
// assembled densely (P = I - gamma J_s with the dense coupled mass matrix), and P against the
// whole Newton matrix I - gamma J of the derivative's difference quotients on a stiff chain.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "../support/dense_reference.hpp"
#include "../support/random_chain.hpp"
#include "../support/spectra.hpp"
#include "chain/newton_matrix.hpp"
#include "chain/workspace.hpp"
#include "mechanics/link_beads.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/modes.hpp"

namespace tethys {
namespace {

// d(ydot)/dy by central differences (steps relative to each entry's scale).
MatX derivativeJacobian(const Model& model, double t, const VecX& y) {
  Workspace ws(model);
  const int n = model.stateSize();
  MatX J = MatX::Zero(n, n);
  VecX yp = y, fp(n), fm(n);
  for (int i = 0; i < model.npos + model.nvel + model.nact; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(y[i]));
    yp[i] = y[i] + h;
    evaluateDerivative(model, ws, t, yp.data(), fp.data());
    yp[i] = y[i] - h;
    evaluateDerivative(model, ws, t, yp.data(), fm.data());
    yp[i] = y[i];
    J.col(i) = (fp - fm) / (2.0 * h);
  }
  return J;
}

// The spectral radius of I - P^-1 N, N = I - gamma J the whole Newton matrix (P factored for
// gamma): how far a modified Newton iteration with P is from Newton's.
double residualSpectralRadius(detail::NewtonMatrix& P, const MatX& J, const VecX& y, double gamma) {
  const int n = static_cast<int>(J.rows());
  const MatX N = MatX::Identity(n, n) - gamma * J;
  MatX error(n, n);  // P^-1 N - I
  for (int i = 0; i < n; ++i) {
    VecX column = N.col(i), z(n);
    P.solve(y.data(), column.data(), z.data());
    error.col(i) = z;
  }
  error -= MatX::Identity(n, n);
  return testing::eigenvalues(error).cwiseAbs().maxCoeff();
}

// P = I - gamma J_s assembled densely from its definition (T 59): J_s's position rows are the
// kinematics qdot = E v, its velocity rows M^-1 (-K q_modal - C v_modal) with M the dense coupled
// mass matrix (tests/support/dense_reference), K and C the links' elastic Jacobians.
MatX denseNewtonMatrix(const Model& model, const Workspace& ws, const VecX& y, double gamma) {
  const int n = model.stateSize(), np = model.npos;
  MatX Js = MatX::Zero(n, n);
  MatX force = MatX::Zero(model.nvel, n);  // generalized forces per unit state entry
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkLayout& L = lm.layout;
    for (int i = 0; i < L.root_position.size; ++i)
      Js(L.root_position.start + i, L.root_velocity.start + i) = 1.0;
    if (lm.isTether()) {
      for (int i = 0; i < L.rates().size; ++i)
        Js(L.coordinates().start + i, L.rates().start + i) = 1.0;
      if (lm.isBeads()) continue;  // (its springs: below, through the chain's J)
      const int nf = lm.tether.modal().nf();
      if (nf == 0) continue;
      detail::ElasticJacobian ej(lm.tether.modal());
      detail::tetherElasticJacobian(lm.tether, ws.data().links[k].tether.delta,
                                    ws.data().links[k].tether.l, ej);
      force.block(L.modal_rate.start - np, L.modal.start, nf, nf) = -ej.stiffness;
      force.block(L.modal_rate.start - np, L.modal_rate.start, nf, nf) = -ej.damping;
    } else {
      for (int i = 0; i < 3; ++i) {
        double unit[3] = {0.0, 0.0, 0.0};
        unit[i] = 1.0;
        Js.block(L.attitude.start, L.angular_rate.start + i, 4, 1) =
            detail::quaternionRate(L.attitude.of(y.data()), unit);
      }
    }
    if (!L.reel_length.empty()) Js(L.reel_length.start, L.reel_rate.start) = 1.0;
    for (int i = 0; i < L.offset.size; ++i) Js(L.offset.start + i, L.offset_rate.start + i) = 1.0;
  }
  const testing::DenseSystem dense = testing::assembleDense(model, ws);
  // A bead tether's springs (T 98) act on its points: K_p on their displacements from the
  // exit's (the exit's own 0: K_p does not see a common translation), C_p on their velocities,
  // both carried to the free velocities by the chain's J (its rows of the link's points).
  int row = 0;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const int nv = lm.nv();
    if (lm.isBeads()) {
      const detail::LinkCache& c = ws.data().links[k];
      const int n = lm.tether.beads;
      std::vector<Mat3> stiffness(n), damping(n);
      detail::beadSegmentJacobians(lm.tether, c.beads.l, c.beads.segments, stiffness, damping);
      MatX K = MatX::Zero(nv, nv), C = MatX::Zero(nv, nv);
      auto join = [](MatX& points, int j, const Mat3& segment) {  // points j and j + 1
        points.block<3, 3>(3 * j, 3 * j) += segment;
        points.block<3, 3>(3 * j + 3, 3 * j + 3) += segment;
        points.block<3, 3>(3 * j, 3 * j + 3) -= segment;
        points.block<3, 3>(3 * j + 3, 3 * j) -= segment;
      };
      for (int j = 0; j < n; ++j) {
        join(K, j, stiffness[j]);
        join(C, j, damping[j]);
      }
      const MatX J_link = dense.J.middleRows(row, nv);
      force.middleCols(lm.layout.bead_offset.start, nv - 3) -=
          J_link.transpose() * K.rightCols(nv - 3);
      force.middleCols(np, model.nvel) -= J_link.transpose() * C * J_link;
    }
    row += nv;
  }
  Js.middleRows(np, model.nvel) = dense.M.ldlt().solve(force);
  return MatX::Identity(n, n) - gamma * Js;
}

TEST(NewtonMatrix, ElasticJacobiansAreTheElasticForcesDerivatives) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 2;
    opt.modes_each = 1 + trial % 3;
    SystemSpec spec = testing::randomChain(rng, opt);
    spec.links[1].tether.tension_only = trial % 2 == 1;
    spec.links[1].tether.damping = 0.02;
    const Model model = compile(spec);
    const LinkModel& lm = model.links[1];
    const TetherModel& tm = lm.tether;
    const int nf = tm.modal().nf();
    VecX y = testing::randomState(model, rng);
    // Taut everywhere for the taut model (its curvature term is dropped where eps < 0, T 58):
    // 1 % strain in the first longitudinal mode (U_1 = xi), the others 0, transverse
    // amplitudes of 1e-3 l.
    const double l = tm.length(10.0).value;
    double* delta = lm.layout.modal.of(y.data());
    const int nx = tm.modal().nx;
    for (int j = 0; j < nf; ++j)
      delta[j] = j == 0 ? 0.01 * l : j < nx ? 0.0 : 1e-3 * l * (rng() % 2 ? 1 : -1);
    if (!tm.tension_only) ASSERT_GT(detail::minProbeStrain(tm.modal(), delta, l, nullptr), 0.0);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, 10.0, y.data(), ydot.data()));
    const detail::TetherCache tc = ws.data().links[1].tether;
    detail::ElasticJacobian ej(tm.modal());
    detail::tetherElasticJacobian(tm, tc.delta, tc.l, ej);
    // Central differences of the generalized forces the derivative uses (tc.strain_grad, the
    // damping force), over the same state's modal coordinates and rates.
    MatX K_dq(nf, nf), C_dq(nf, nf);
    for (int j = 0; j < nf; ++j) {
      for (int rate = 0; rate < 2; ++rate) {
        const int index = (rate ? lm.layout.modal_rate.start : lm.layout.modal.start) + j;
        const double h = 1e-7 * std::max(1.0, std::abs(y[index]));
        VecX diff[2];
        for (int s = 0; s < 2; ++s) {
          VecX ys = y;
          ys[index] += s == 0 ? h : -h;
          evaluateDerivative(model, ws, 10.0, ys.data(), ydot.data());
          diff[s] = rate ? VecX(-ws.data().links[1].tether.damping_force)
                         : VecX(ws.data().links[1].tether.strain_grad);
        }
        (rate ? C_dq : K_dq).col(j) = (diff[0] - diff[1]) / (2.0 * h);
      }
    }
    // A tension-only tether's forces are C^1 only: its Hessian jumps where eps crosses 0 at a
    // Gauss node, which a random state may place within a difference step of one.
    const double tolerance = tm.tension_only ? 1e-4 : 1e-6;
    EXPECT_LE((ej.stiffness - K_dq).norm(), tolerance * K_dq.norm()) << "trial " << trial;
    EXPECT_LE((ej.damping - C_dq).norm(), tolerance * C_dq.norm()) << "trial " << trial;
    EXPECT_GT(K_dq.norm(), 0.0);
  }
}

// A bead tether's segment Jacobians (T 98) against central differences of its points' forces h
// (T 94) over its beads' offsets (damping off: its geometric terms are not kept) and over their
// velocities (damping on), at random states with about half the segments taut. The gravity
// gradient in the differences is 1e-10 of the springs' terms.
TEST(NewtonMatrix, BeadSpringJacobiansAreTheForcesDerivatives) {
  std::mt19937 rng(5);
  int taut = 0;
  for (int trial = 0; trial < 12; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 3;
    opt.time_varying = false;
    SystemSpec spec = testing::randomChain(rng, opt);
    testing::withBeadTethers(spec, rng);
    const bool velocities = trial % 2 == 1;
    spec.links[1].tether.damping = velocities ? 0.05 : 0.0;
    const Model model = compile(spec);
    const LinkModel& lm = model.links[1];
    const int n = lm.tether.beads, nv = lm.nv();
    VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, 10.0, y.data(), ydot.data()));
    const detail::LinkCache c = ws.data().links[1];
    const int taut_here = static_cast<int>((c.beads.segments.strain.array() > 0.0).count());
    if (taut_here == 0) continue;  // (all slack: nothing but the gravity gradient to compare)
    taut += taut_here;
    std::vector<Mat3> stiffness(n), damping(n);
    detail::beadSegmentJacobians(lm.tether, c.beads.l, c.beads.segments, stiffness, damping);
    MatX numeric(nv, 3 * n);
    const StateSlice slice = velocities ? lm.layout.bead_velocity : lm.layout.bead_offset;
    for (int i = 0; i < 3 * n; ++i) {
      const double h = 1e-7 * std::max(1.0, std::abs(y[slice.start + i]));
      VecX diff[2];
      for (int side = 0; side < 2; ++side) {
        VecX ys = y;
        ys[slice.start + i] += side == 0 ? h : -h;
        evaluateDerivative(model, ws, 10.0, ys.data(), ydot.data());
        diff[side] = ws.data().links[1].h;
      }
      numeric.col(i) = -(diff[0] - diff[1]) / (2.0 * h);
    }
    // -dh/d(points): segment j + 1's blocks on points j and j + 1; the beads' columns
    MatX full = MatX::Zero(nv, nv);
    for (int j = 0; j < n; ++j) {
      const Mat3& segment = velocities ? damping[j] : stiffness[j];
      full.block<3, 3>(3 * j, 3 * j) += segment;
      full.block<3, 3>(3 * j + 3, 3 * j + 3) += segment;
      full.block<3, 3>(3 * j, 3 * j + 3) -= segment;
      full.block<3, 3>(3 * j + 3, 3 * j) -= segment;
    }
    const MatX kept = full.rightCols(3 * n);
    EXPECT_LE((kept - numeric).norm(), 1e-6 * numeric.norm()) << "trial " << trial;
    EXPECT_GT(numeric.norm(), 0.0);
  }
  EXPECT_GT(taut, 20);
}

TEST(NewtonMatrix, OrderNSolveIsTheDenseSolve) {
  std::mt19937 rng(11);
  double worst = 0.0;
  long taut_segments = 0;
  for (int trial = 0; trial < 24; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 1 + static_cast<int>(rng() % 7);
    opt.pinned = trial % 2 == 0;
    opt.time_varying = trial % 3 == 0;
    SystemSpec spec = testing::randomChain(rng, opt);
    if (trial >= 12) {  // (bead tethers: their springs' blocks in the sweep, T 99)
      opt.time_varying = false;
      spec = testing::randomChain(rng, opt);
      testing::withBeadTethers(spec, rng);
    }
    const Model model = compile(spec);
    const VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, 50.0, y.data(), ydot.data()));
    for (int k = 0; k < model.numLinks(); ++k)
      if (model.links[k].isBeads())
        taut_segments += (ws.data().links[k].beads.segments.strain.array() > 0.0).count();
    const double gamma = std::pow(10.0, -3.0 + 4.0 * (trial % 5) / 4.0);  // 1e-3 .. 10 s
    detail::NewtonMatrix P(model);
    P.capture(ws);
    ASSERT_TRUE(P.factor(gamma));
    const MatX P_dense = denseNewtonMatrix(model, ws, y, gamma);
    const Eigen::PartialPivLU<MatX> lu(P_dense);
    for (int rep = 0; rep < 3; ++rep) {
      const VecX r = VecX::Random(model.stateSize());
      VecX z(model.stateSize());
      P.solve(y.data(), r.data(), z.data());
      const VecX z_dense = lu.solve(r);
      // The residual of the order-N solution in the dense matrix, against the sizes of its terms.
      const double residual = (P_dense * z - r).norm() / (P_dense.norm() * z.norm() + r.norm());
      worst = std::max(worst, residual);
      EXPECT_LE(residual, 1e-12) << "trial " << trial << " links " << opt.links;
    }
  }
  EXPECT_GT(taut_segments, 20);  // (the bead tethers' springs were in it)
  RecordProperty("worst_relative_residual", std::to_string(worst));  // 4.7e-14 measured
}

// The terms P leaves out (T 59) are of the order of the orbital rates: Coriolis 2 n, gravity
// gradient 3 n^2, the bodies' rates (of order n in the initial state), so the spectral radius of
// I - P^-1 N = gamma P^-1 (J - J_s) is a few gamma n, while gamma |lambda(J)| (the stiffness the
// Newton iteration must handle) reaches 2e3. Measured on this chain: 2.5e-5, 2.6e-4, 3.9e-3 and
// 5.0e-2 at gamma = 0.01, 0.1, 1 and 10 s (n = 1.13e-3 rad/s); the bound is 10 gamma n.
TEST(NewtonMatrix, ApproximatesTheNewtonMatrixOfAStiffChain) {
  const Model model = compile(testing::benchmarkChain(11, 3));
  const VecX y = initialState(model);
  const double t = 0.0, n_orbit = model.orbit.meanMotion();
  Workspace ws(model);
  VecX ydot(model.stateSize());
  ASSERT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot.data()));
  const MatX J = derivativeJacobian(model, t, y);
  const int n = model.stateSize();
  const double fastest = testing::eigenvalues(J).cwiseAbs().maxCoeff();
  EXPECT_GT(fastest, 100.0);  // [1/s] the chain is stiff: 243 1/s against n = 1.1e-3 rad/s
  detail::NewtonMatrix P(model);
  P.capture(ws);
  for (double gamma : {1e-2, 1e-1, 1.0, 10.0}) {
    ASSERT_TRUE(P.factor(gamma));
    const double rho = residualSpectralRadius(P, J, y, gamma);
    EXPECT_LE(rho, 10.0 * gamma * n_orbit)
        << "gamma " << gamma << " s, gamma |lambda(J)| " << gamma * fastest;
  }
}

// A stiff bead tether (T 99): a pinned 1e5 kg base, 10 beads of a 1 km line (EA 20 kN, 5 g/m,
// 0.5 % stretched) and a 50 kg tip. P against the whole Newton matrix, as for the assumed modes
// above (the bound 10 gamma n), and the power iteration's fastest elastic frequency (T 61)
// against the fastest |lambda| of the derivative's Jacobian (within 1 %).
TEST(NewtonMatrix, ApproximatesTheNewtonMatrixOfAStiffBeadTether) {
  std::mt19937 rng(3);
  SystemSpec spec = testing::randomChain(rng, testing::RandomChainOptions{});
  spec.orbit.first_link = FirstLinkMode::kPinned;
  spec.links[0].rigid.mass = 1e5;
  spec.links[0].rigid.inertia_cm = 1e5 * Mat3::Identity();
  spec.links[0].rigid.center_of_mass.setZero();
  TetherSpec& t = spec.links[1].tether;
  t.beads = 10;
  t.n_longitudinal = t.n_in_plane = t.n_out_of_plane = 0;
  t.ea = 2e4;
  t.density = 5e-3;
  t.damping = 0.0;
  t.length = Profile::constant(1000.0);
  spec.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  spec.links[2].rigid.mass = 50.0;
  spec.links[2].rigid.inertia_cm = 5.0 * Mat3::Identity();
  spec.links[2].rigid.center_of_mass.setZero();
  const Model model = compile(spec);
  VecX y = initialState(model);
  const StateSlice beads = model.links[1].layout.bead_offset;
  for (int i = 0; i < beads.size; ++i) y[beads.start + i] *= 1.005;
  const double t0 = 0.0, n_orbit = model.orbit.meanMotion();
  Workspace ws(model);
  VecX ydot(model.stateSize());
  ASSERT_TRUE(evaluateDerivative(model, ws, t0, y.data(), ydot.data()));
  const MatX J = derivativeJacobian(model, t0, y);
  const int n = model.stateSize();
  const double fastest = testing::eigenvalues(J).cwiseAbs().maxCoeff();
  detail::NewtonMatrix P(model);
  P.capture(ws);
  const double power = P.fastestElasticFrequency();
  std::printf("stiff bead tether: fastest |lambda| %.4f 1/s, power iteration %.4f rad/s\n", fastest,
              power);
  EXPECT_GT(fastest, 30.0);
  EXPECT_NEAR(power, fastest, 0.01 * fastest);
  P.capture(ws);
  for (double gamma : {1e-2, 1e-1, 1.0, 10.0}) {
    ASSERT_TRUE(P.factor(gamma));
    const double rho = residualSpectralRadius(P, J, y, gamma);
    std::printf("gamma %.2f s: spectral radius of I - P^-1 N %.3e (gamma n %.2e)\n", gamma, rho,
                gamma * n_orbit);
    EXPECT_LE(rho, 10.0 * gamma * n_orbit) << "gamma " << gamma << " s";
  }
}

// T 61: the power iteration's fastest elastic frequency against the fastest natural mode of the
// whole linearized system (theory.md 12, dense eigenvalues; |lambda|, the undamped frequency): on
// the stiff chain with 1 and 3 modes per direction the two differ by gravity gradient and
// inertial coupling, orders of magnitude below the elastic terms at these frequencies (0.85 and
// 14.2 rad/s). Measured: 0.850624 against 0.850625; 14.170 against 14.230, where 60 iterations
// stop inside the cluster of the five tethers' third modes; the bound is 1 %.
TEST(NewtonMatrix, FastestElasticFrequencyIsTheFastestNaturalMode) {
  for (int modes : {1, 3}) {
    const Model model = compile(testing::stiffChain(11, modes));
    const VecX y = initialState(model);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, 0.0, y.data(), ydot.data()));
    detail::NewtonMatrix P(model);
    P.capture(ws);
    const double fastest = P.fastestElasticFrequency();
    double reference = 0.0;  // |lambda|: the undamped natural frequency (the fastest modes'
    for (const Mode& m : naturalModes(linearize(model, 0.0, y)))  // damping ratio is 0.16)
      reference = std::max(reference, std::abs(m.eigenvalue));
    EXPECT_NEAR(fastest, reference, 0.01 * reference) << modes << " mode(s) per direction";
  }
}

}  // namespace
}  // namespace tethys
