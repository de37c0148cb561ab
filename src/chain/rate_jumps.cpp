// Velocity jumps at the breakpoints of the prescribed lengths (rate_jumps.hpp).
#include "chain/rate_jumps.hpp"
#include "chain/passes.hpp"

#include "mechanics/links.hpp"

namespace tethys::detail {

bool applyRateJumps(const Model& model, Workspace& ws, double t, double* y) {
  const int n = model.numLinks();
  bool any = false;
  for (const LinkModel& lm : model.links)
    if (lm.isTether() && lm.tether.length.rateJump(t) != 0.0) any = true;
  if (!any) return false;
  // The state before the jump: the profiles as limits from before t.
  computePositions(model, ws, t, y, ProfileSide::kBefore);
  computeVelocities(model, ws, y);
  computeLinkTerms(model, ws);  // M and B (h and gamma are replaced below)
  for (int k = 0; k < n; ++k) {
    const LinkModel& lm = model.links[k];
    LinkCache& c = ws.data().links[k];
    c.h.setZero();
    c.gamma.setZero();
    if (k > 0 && model.links[k - 1].isTether()) {  // the tip moves with ldot: T i dldot
      const LinkCache& p = ws.data().links[k - 1];
      c.gamma = p.T.col(0) * model.links[k - 1].tether.length.rateJump(t);
    }
    if (!lm.isTether()) continue;
    const double dl = lm.tether.length.rateJump(t);
    if (dl == 0.0) continue;
    // The link's momentum changes by m int (dR/dq)^T T s dxi dldot at fixed velocities.
    tetherLengthColumn(lm.tether.modal(), c, c.tether, dl, c.h.data());
  }
  // The chain's response to the impulses: vdot now holds the velocity jumps. (A reel under
  // tension control keeps its rate through the jump: its brake holds during the impulse.)
  bool definite = true;
  for (int k = 0; k < n; ++k) definite = eliminateJoint(model, ws.data(), k) && definite;
  for (int k = n - 1; k >= 0; --k) substituteJoint(model, ws.data(), k, definite);
  for (int k = 0; k < n; ++k) {
    const LinkLayout& L = model.links[k].layout;
    const VecX& dv = ws.data().links[k].vdot;
    double* v = L.velocities.of(y);
    const int first = L.firstStateVelocity();  // a free first link's Ddot is a state
    for (int i = first; i < L.nv; ++i) v[i - first] += dv[i];
  }
  return true;
}

}  // namespace tethys::detail
