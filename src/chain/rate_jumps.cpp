// Velocity jumps at the breakpoints of the prescribed lengths (rate_jumps.hpp).
#include "chain/rate_jumps.hpp"
#include "chain/passes.hpp"

#include <vector>

#include "mechanics/links.hpp"

namespace tethys::detail {

bool applyRateJumps(const Model& model, Workspace& ws, double t, double* y) {
  std::vector<double> jumps(model.links.size(), 0.0);
  bool any = false;
  for (size_t k = 0; k < model.links.size(); ++k) {
    const LinkModel& lm = model.links[k];
    if (lm.isTether()) jumps[k] = lm.tether.length.rateJump(t);
    any = any || jumps[k] != 0.0;
  }
  if (!any) return false;
  // The state before the jump: the profiles as limits from before t.
  applyLengthRateJumps(model, ws, t, y, ProfileSide::kBefore, jumps);
  return true;
}

void applyLengthRateJumps(const Model& model, Workspace& ws, double t, double* y, ProfileSide side,
                          const std::vector<double>& jumps) {
  const int n = model.numLinks();
  computePositions(model, ws, t, y, side);
  computeVelocities(model, ws, y);
  computeLinkTerms(model, ws);  // M and B (h and gamma are replaced below)
  for (int k = 0; k < n; ++k) {
    const LinkModel& lm = model.links[k];
    LinkCache& c = ws.data().links[k];
    c.h.setZero();
    c.gamma.setZero();
    const int parent = lm.parent;
    if (parent >= 0 && model.links[parent].isTether())  // the tip moves with ldot: T i dldot
      c.gamma = ws.data().links[parent].T.col(0) * jumps[parent];
    if (!lm.isTether() || jumps[k] == 0.0) continue;
    // The link's momentum changes by m int (dR/dq)^T T s dxi dldot at fixed velocities.
    tetherLengthColumn(lm.tether.modal(), c, c.tether, jumps[k], c.h.data());
  }
  // (A reel under tension control keeps its rate through the jump: its brake holds during the
  // impulse.)
  applyImpulses(model, ws, y);
  for (int k = 0; k < n; ++k) {
    const LinkLayout& L = model.links[k].layout;
    if (!L.reel_rate.empty()) *L.reel_rate.of(y) += jumps[k];  // a controlled reel's own rate
  }
}

void applyImpulses(const Model& model, Workspace& ws, double* y) {
  const int n = model.numLinks();
  // The chain's response to the impulses: vdot holds the velocity jumps.
  bool definite = true;
  for (int k = 0; k < n; ++k) definite = eliminateJoint(model, ws.data(), k) && definite;
  for (int k = n - 1; k >= 0; --k) substituteJoint(model, ws.data(), k, definite);
  for (int k = 0; k < n; ++k) {
    const LinkLayout& L = model.links[k].layout;
    const VecX& dv = ws.data().links[k].vdot;
    double* v = L.velocities.of(y);
    const int first = L.firstStateVelocity();  // a free root's Ddot is a state
    for (int i = first; i < L.nv; ++i) v[i - first] += dv[i];
  }
}

}  // namespace tethys::detail
