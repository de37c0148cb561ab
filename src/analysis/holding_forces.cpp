// Inverse dynamics (docs/theory.md 6, T 18): the generalized forces that hold every coordinate
// in its present motion, by one outward and one inward sweep over the chain. O(N).
#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/model.hpp"

namespace tethys {

namespace {

// One inverse-dynamics sweep with every free acceleration zero except link 0's translation,
// which is a0: link accelerations from the joint biases, then the joint forces backward. The
// residuals M vdot - h (+ B^T lambda of the link below) go to `holding` (state order), and
// link 0's translational residual is returned.
Vec3 holdingSweep(const Model& model, Workspace& ws, const Vec3& a0, VecX& holding) {
  const int n = model.numLinks();
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.data().links[k];
    c.vdot.setZero();
    if (k == 0) {
      c.vdot.head<3>() = a0;
    } else {
      const LinkCache& p = ws.data().links[k - 1];
      c.vdot.head<3>() = c.gamma;
      c.vdot.head<3>().noalias() += p.B * p.vdot;
    }
  }
  Vec3 link0_force = Vec3::Zero();
  for (int k = n - 1; k >= 0; --k) {
    LinkCache& c = ws.data().links[k];
    VecX res = c.M * c.vdot - c.h;
    if (k + 1 < n) res += c.B.transpose() * ws.data().links[k + 1].lambda;
    const LinkLayout& L = model.links[k].layout;
    const bool joint = !L.hasRootState();  // a free first link has no joint at its root
    c.lambda = joint ? Vec3(res.head<3>()) : Vec3::Zero();
    res.head<3>() -= c.lambda;
    if (k == 0) link0_force = res.head<3>();
    const int first = L.firstStateVelocity();
    for (int i = first; i < L.nv; ++i)
      holding[L.velocities.start - model.npos + i - first] = res[i];
  }
  return link0_force;
}

}  // namespace

void holdingForces(const Model& model, Workspace& ws, double t, const double* y, VecX& holding) {
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  computeLinkTerms(model, ws);
  // A pinned first link follows the reference orbit (its joint supplies the holding force).
  const Vec3 a_ref = ws.data().orbit_state.a;
  const Vec3 f0 = holdingSweep(model, ws, a_ref, holding);
  if (!model.links[0].layout.hasRootState()) return;
  // A free system is held relative to its centre of mass: the whole chain translates with the
  // acceleration a0 at which no force is needed on link 0's position. Shifting every link's
  // translational acceleration by da changes that force by (total mass) da, exactly (the
  // joints pass the translational rows of every link to link 0), so one correction is exact.
  double total_mass = 0.0;
  for (const LinkCache& c : ws.data().links) total_mass += c.m;
  holdingSweep(model, ws, a_ref - f0 / total_mass, holding);
}

}  // namespace tethys
