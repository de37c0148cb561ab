// Recombined starts for the relative-equilibrium search (docs/theory.md 12.4, T 55a).
#include "analysis/equilibrium_recombination.hpp"

#include <algorithm>

#include "analysis/relative_motion.hpp"
#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"

namespace tethys::detail {

namespace {

// Two placements are one group when no entry differs by more than this (5 % of a body's
// inertia, 5 cm of an offset, 0.05 of a tether's direction or of a mode's size).
constexpr double kSamePlacement = 0.05;

}  // namespace

Recombination::Recombination(const Model& model, double t, const std::vector<bool>& solve_links)
    : model_(model),
      t_(t),
      solve_(solve_links.empty() ? std::vector<bool>(model.numLinks(), true) : solve_links),
      groups_(model.numLinks()),
      member_(model.numLinks()) {}

std::vector<VecX> Recombination::placements(const VecX& y) const {
  Workspace ws(model_);
  computePositions(model_, ws, t_, y.data());
  const Mat3 L = orbitalFrameAt(ws.data().orbit_state).L;
  std::vector<VecX> out;
  for (int k = 0; k < model_.numLinks(); ++k) {
    const LinkCache& c = ws.data().links[k];
    const Mat3 R = L.transpose() * c.T;  // link axes -> L
    const LinkModel& lm = model_.links[k];
    if (lm.isTether()) {
      const ModalIntegrals& mi = lm.tether.modal();
      VecX p(3 + mi.nf());
      p.head<3>() = R.col(0);
      const double size = 1e-3 * c.tether.l;  // (a mode's size, T 52)
      for (int i = 0; i < mi.nf(); ++i)
        p[3 + i] = c.tether.delta[i] / std::max(std::abs(c.tether.delta[i]), size);
      out.push_back(std::move(p));
      continue;
    }
    const Vec3 cm = c.S_B / c.m;
    const Mat3 I_cm = c.J_B - c.m * (cm.squaredNorm() * Mat3::Identity() - cm * cm.transpose());
    const Mat3 I_L = R * I_cm * R.transpose() / I_cm.trace();
    VecX p(15);
    p.head<9>() = Eigen::Map<const VecX>(I_L.data(), 9);
    p.segment<3>(9) = R * cm;
    p.segment<3>(12) = R * c.p_B;
    out.push_back(std::move(p));
  }
  return out;
}

int Recombination::groupOf(int k, const VecX& placement) {
  std::vector<VecX>& g = groups_[k];
  for (size_t i = 0; i < g.size(); ++i)
    if ((g[i] - placement).cwiseAbs().maxCoeff() <= kSamePlacement) return static_cast<int>(i);
  g.push_back(placement);
  return static_cast<int>(g.size()) - 1;
}

std::vector<VecX> Recombination::starts(const EquilibriumSearch& search) {
  const int n = model_.numLinks();
  // The groups of the taut equilibria found since the last call (the distinct ones are only
  // appended to), and a member of each group.
  for (int e = static_cast<int>(keys_.size()); e < static_cast<int>(search.distinct.size()); ++e) {
    const DistinctEquilibrium& d = search.distinct[e];
    keys_.emplace_back();
    if (!d.taut) continue;
    const std::vector<VecX> p = placements(d.equilibrium.y);
    std::vector<int>& key = keys_.back();
    for (int k = 0; k < n; ++k) {
      key.push_back(groupOf(k, p[k]));
      if (static_cast<int>(member_[k].size()) <= key[k]) member_[k].push_back(e);
    }
    combinations_.insert(key);
    taut_.push_back(e);
  }
  std::vector<VecX> out;
  for (int e : taut_)
    for (int k = 0; k < n; ++k) {
      if (!solve_[k]) continue;
      for (int g = 0; g < static_cast<int>(member_[k].size()); ++g) {
        if (g == keys_[e][k]) continue;
        std::vector<int> key = keys_[e];
        key[k] = g;
        if (!combinations_.insert(key).second) continue;
        // Link k's configuration and rates (at rest in L: both states are) from the other.
        VecX y = search.distinct[e].equilibrium.y;
        const VecX& other = search.distinct[member_[k][g]].equilibrium.y;
        const LinkLayout& L = model_.links[k].layout;
        for (const StateSlice& s : {L.positions, L.velocities})
          std::copy(s.of(other.data()), s.of(other.data()) + s.size, s.of(y.data()));
        out.push_back(std::move(y));
      }
    }
  return out;
}

}  // namespace tethys::detail
