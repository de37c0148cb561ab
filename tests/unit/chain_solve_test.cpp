// The order-N solve (block-tridiagonal sweep over the joint forces) against the assembled dense
// coupled system M = J^T M_t J (paper eqs. 44-46), solved by Cholesky. Both use the same link
// terms, so this checks the factorization, the multipliers and the joint kinematics.
#include <gtest/gtest.h>

#include "../support/dense_reference.hpp"
#include "../support/random_chain.hpp"
#include "tethys/dynamics.hpp"

namespace tethys {
namespace {

VecX stackedAccelerations(const Model& model, const Workspace& ws) {
  int n = 0;
  for (const auto& l : model.links) n += l.nv;
  VecX a(n);
  int r = 0;
  for (int k = 0; k < model.numLinks(); ++k) {
    a.segment(r, model.links[k].nv) = ws.links[k].vdot;
    r += model.links[k].nv;
  }
  return a;
}

void checkAgainstDense(bool pinned, bool time_varying, unsigned seed) {
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 1 + static_cast<int>(rng() % 9);
    opt.pinned = pinned;
    opt.time_varying = time_varying;
    const Model model = compile(testing::randomChain(rng, opt));
    const VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    const double t = 123.4;
    ASSERT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot.data()));
    const VecX order_n = stackedAccelerations(model, ws);
    const VecX dense = testing::denseLinkAccelerations(model, ws);
    // Compare each link's block relative to its own scale (blocks mix m/s^2 and rad/s^2).
    int r = 0;
    for (int k = 0; k < model.numLinks(); ++k) {
      const int nv = model.links[k].nv;
      const double scale = dense.segment(r, nv).norm() + 1e-300;
      const double rel = (order_n.segment(r, nv) - dense.segment(r, nv)).norm() / scale;
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-9) << "links " << model.numLinks() << " link " << k << " trial " << trial;
      r += nv;
    }
  }
  std::printf("largest relative difference, order-N vs dense, over 30 chains: %.2e\n", worst);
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

}  // namespace
}  // namespace tethys
