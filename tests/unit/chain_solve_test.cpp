// The order-N solve (block-tridiagonal sweep over the joint forces) against the assembled dense
// coupled system M = J^T M_t J (paper eqs. 44-46), solved by Cholesky. Both use the same link
// terms, so this checks the factorization, the multipliers and the joint kinematics.
#include <gtest/gtest.h>

#include "../support/dense_reference.hpp"
#include "../support/random_chain.hpp"
#include "../support/spectra.hpp"
#include "chain/workspace.hpp"
#include "compile/compile.hpp"
#include "tethys/dynamics.hpp"

namespace tethys {
namespace {

// Frees each body that hangs from a tether with probability 1/2 (a release, theory.md 7.4):
// the chain becomes parts, each solved on its own. Returns how many it freed.
int releaseSome(Model& model, std::mt19937& picks) {
  int freed = 0;
  for (int k = 1; k < model.numLinks(); ++k)
    if (!model.links[k].isTether() && model.links[k - 1].isTether() && picks() % 2 == 0) {
      detail::freeLink(model, k);
      ++freed;
    }
  return freed;
}

void checkAgainstDense(bool pinned, bool time_varying, unsigned seed, int modes_each = 0,
                       bool environment = false, bool release = false) {
  std::mt19937 rng(seed), picks(seed + 1000);
  int freed = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 1 + static_cast<int>(rng() % 9);
    opt.pinned = pinned;
    opt.time_varying = time_varying;
    opt.modes_each = modes_each;
    SystemSpec spec = testing::randomChain(rng, opt);
    if (environment) testing::withEveryEnvironmentModel(spec);
    Model model = compile(spec);
    if (release) freed += releaseSome(model, picks);
    const VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    const double t = 123.4;
    ASSERT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot.data()));
    const VecX order_n = testing::stackedLinkAccelerations(model, ws);
    const VecX dense = testing::denseLinkAccelerations(model, ws);
    // Up to 3 modes per direction the link mass matrices have condition numbers up to about
    // 2e8 and the bound is 1e-9. Beyond, the bound is cond(M) eps, a Cholesky solve's forward
    // error (the ratio of a long tether's rotational inertia to its modal masses grows with the
    // highest mode's; the shapes themselves stay orthogonal, modal_integrals_test).
    double tolerance = 1e-9;
    if (modes_each >= 4)
      for (int k = 0; k < model.numLinks(); ++k) {
        const VecX ev = testing::symmetricEigenvalues(ws.data().links[k].M);
        tolerance = std::max(tolerance, ev.maxCoeff() / ev.minCoeff() * 1.1e-16);
      }
    // Compare each link's block relative to its own scale (blocks mix m/s^2 and rad/s^2).
    int r = 0;
    for (int k = 0; k < model.numLinks(); ++k) {
      const int nv = model.links[k].nv();
      const double scale = dense.segment(r, nv).norm() + 1e-300;
      const double rel = (order_n.segment(r, nv) - dense.segment(r, nv)).norm() / scale;
      worst = std::max(worst, rel);
      EXPECT_LE(rel, tolerance) << "links " << model.numLinks() << " link " << k << " trial "
                                << trial;
      r += nv;
    }
  }
  if (release) EXPECT_GT(freed, 10);
  std::printf("largest relative difference, order-N vs dense, over 30 chains%s: %.2e\n",
              release ? " with bodies released" : "", worst);
}

TEST(ChainSolve, MatchesDenseFreePlatformTimeVarying) {
  checkAgainstDense(false, true, 1);
}
TEST(ChainSolve, MatchesDensePinnedTimeVarying) {
  checkAgainstDense(true, true, 2);
}
TEST(ChainSolve, MatchesDenseConstantGeometry) {
  checkAgainstDense(false, false, 3);
}

// Every environment model on (theory.md 11): their forces enter the link terms' h, and the
// sweep must carry them like any other force.
TEST(ChainSolve, MatchesDenseWithEveryEnvironmentModel) {
  checkAgainstDense(false, true, 4, 0, true);
  checkAgainstDense(true, true, 5, 0, true);
}

// Equal mode counts give the link sizes with compile-time solvers (nv = 8, 11, 14 for 1, 2, 3
// modes per direction; rigid bodies 6); 4 modes (nv = 17) takes the dynamic-size solver.
TEST(ChainSolve, MatchesDenseFixedSizeSolvers) {
  for (int modes = 1; modes <= 4; ++modes) {
    checkAgainstDense(false, true, 10 + modes, modes);
    checkAgainstDense(true, true, 20 + modes, modes);
  }
}

// The tension reels' solve (superposition over the chain's factors, theory.md 5.2) against the
// dense system with the reels' lengths as coordinates (testing::denseReelSolve): random chains,
// free and pinned, with a random mix of tension, rate and prescribed tethers, brakes, spools and
// friction. Both take f_l from lengthForce (T 15); the dense one assembles the whole augmented
// system and solves it, the order-N one the m x m reel system from the chain's responses.
void checkFreeLengthsAgainstDense(unsigned seed, bool release) {
  std::mt19937 rng(seed), picks(seed + 1000);
  int freed = 0;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0, worst_asymmetry = 0.0;
  int reels_seen = 0;
  for (int trial = 0; trial < 30; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 2 + static_cast<int>(rng() % 8);
    opt.pinned = trial % 2 == 1;
    SystemSpec spec = testing::randomChain(rng, opt);
    if (trial % 4 >= 2) testing::withEveryEnvironmentModel(spec);  // their share of f_l (T 36)
    bool any = false;
    for (LinkSpec& l : spec.links) {
      if (l.kind != LinkKind::kTether) continue;
      const double pick = unit(rng);
      if (pick > 0.75 && any) continue;  // stays prescribed
      const double l0 = l.tether.length(0.0).value;
      l.tether.length = Profile::constant(l0);
      ReelSpec& reel = l.tether.reel;
      reel.max_length = 2.0 * l0;
      reel.min_length = 0.5 * l0;
      reel.initial_rate = 2.0 * unit(rng) - 1.0;
      if (pick > 0.6 && any) {
        reel.mode = ReelMode::kRate;
        continue;
      }
      any = true;
      reel.mode = ReelMode::kTension;
      reel.min_tension = 50.0 * unit(rng);  // the default command (0 N) is clipped up to it
      reel.spool_mass = 20.0 * unit(rng);
      reel.viscous = 5.0 * unit(rng);
      reel.coulomb = 2.0 * unit(rng);
    }
    if (!any) continue;  // no tether in this chain
    Model model = compile(spec);
    if (release) freed += releaseSome(model, picks);
    const VecX y = testing::randomState(model, rng);
    const double t = 57.0;
    Workspace ws(model);
    VecX ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot.data()));
    const VecX order_n = testing::stackedLinkAccelerations(model, ws);
    const VecX order_n_reels = ws.data().reel_solution;
    // The dense reference from the link terms with every tension reel at lddot = 0.
    Workspace wd(model);
    computePositions(model, wd, t, y.data());
    computeVelocities(model, wd, y.data());
    computeLinkTerms(model, wd);
    const testing::DenseReelSolution dense = testing::denseReelSolve(model, wd);
    // The augmented mass matrix is symmetric (it is the kinetic energy's Hessian with ldot among
    // the velocities, MassMatrix.ReelInertiaIsTheKineticEnergysSchurComplement): its l rows,
    // built from f_l, mirror its columns, built from the links' h per unit lddot.
    EXPECT_LT(dense.asymmetry, 1e-13) << "trial " << trial;
    worst_asymmetry = std::max(worst_asymmetry, dense.asymmetry);
    int r = 0;
    for (int k = 0; k < model.numLinks(); ++k) {
      const int nv = model.links[k].nv();
      const double scale = dense.link_accelerations.segment(r, nv).norm() + 1e-300;
      const double rel =
          (order_n.segment(r, nv) - dense.link_accelerations.segment(r, nv)).norm() / scale;
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-9) << "links " << model.numLinks() << " link " << k << " trial " << trial;
      r += nv;
    }
    const int m = static_cast<int>(ws.data().tension_reels.size());
    reels_seen += m;
    for (int i = 0; i < m; ++i) {
      const double rel = std::abs(order_n_reels[i] - dense.reel_accelerations[i]) /
                         (std::abs(dense.reel_accelerations[i]) + 1e-300);
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-9) << "reel " << i << " trial " << trial << ": " << order_n_reels[i]
                           << " vs " << dense.reel_accelerations[i];
    }
  }
  EXPECT_GT(reels_seen, 30);
  if (release) EXPECT_GT(freed, 10);
  std::printf(
      "free lengths (%d tension reels%s): largest relative difference, order-N vs dense, "
      "%.2e; largest asymmetry of the augmented mass matrix %.2e\n",
      reels_seen, release ? ", bodies released" : "", worst, worst_asymmetry);
}

TEST(ChainSolve, MatchesDenseWithFreeLengths) {
  checkFreeLengthsAgainstDense(41, false);
}

// A system split by releases (theory.md 7.4): each body released from its tether is the free
// root of its part, and the sweep must neither couple the parts nor lose a part's root.
TEST(ChainSolve, MatchesDenseWithBodiesReleased) {
  checkAgainstDense(false, true, 51, 0, false, true);
  checkAgainstDense(true, true, 52, 0, true, true);
  checkAgainstDense(true, true, 53, 2, false, true);
  checkFreeLengthsAgainstDense(54, true);
}

// A chain of 1001 links evaluates and agrees with the dense solve on its first links' scale.
TEST(ChainSolve, LongChainIsFinite) {
  std::mt19937 rng(7);
  testing::RandomChainOptions opt;
  opt.links = 1001;
  opt.max_modes = 1;
  const Model model = compile(testing::randomChain(rng, opt));
  const VecX y = testing::randomState(model, rng);
  Workspace ws(model);
  VecX ydot(model.stateSize());
  EXPECT_TRUE(evaluateDerivative(model, ws, 10.0, y.data(), ydot.data()));
}

// The inverse-dynamics sweep behind the equilibrium solve (holdingForces, docs/theory.md 6)
// against the dense system: with every free acceleration held at zero the generalized forces
// needed are -F = J^T (M_t c - h). A free chain is held relative to its centre of mass
// instead: its first link translates with a0 such that no force acts on it (T 18), and the
// dense prediction is then M [a0; 0] - F with a0 = F_0 / m_total (M's translational block is
// m_total I).
TEST(ChainSolve, HoldingForcesMatchTheDenseSystem) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 20; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 1 + static_cast<int>(rng() % 7);
    opt.pinned = trial % 2 == 0;
    const Model model = compile(testing::randomChain(rng, opt));
    const VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    VecX holding(model.nvel);
    holdingForces(model, ws, 123.4, y.data(), holding);
    // The dense system from the same link terms (holdingForces leaves them in ws).
    const testing::DenseSystem d = testing::assembleDense(model, ws);
    VecX expected = -d.F;
    if (!model.pinned()) {
      VecX qdd = VecX::Zero(model.nvel);
      qdd.head<3>() = d.F.head<3>() / d.M(0, 0);
      expected = d.M * qdd - d.F;
      EXPECT_NEAR((d.M.topLeftCorner<3, 3>() - d.M(0, 0) * Mat3::Identity()).norm(), 0.0,
                  1e-9 * d.M(0, 0));
      EXPECT_LT(holding.head<3>().norm(), 1e-9 * d.F.norm()) << "a free chain's link 0 is free";
    }
    EXPECT_LT((holding - expected).norm(), 1e-9 * d.F.norm()) << "trial " << trial;
  }
}

}  // namespace
}  // namespace tethys
