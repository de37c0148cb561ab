// Starts for the relative-equilibrium search that recombine the links' configurations of the
// equilibria found so far (docs/theory.md 12.4, T 55a). Private to the library.
#pragma once

#include <set>
#include <vector>

#include "tethys/model.hpp"
#include "tethys/modes.hpp"

namespace tethys::detail {

/// The links of a chain are coupled only through their joints, so its equilibria are near the
/// products of each link's own (a station's attitude x the tether up or down x the tip body
/// outboard or inboard): a combination that random starts missed is found from a start that
/// takes one link's configuration from another equilibrium. Each link's configurations are
/// grouped by their placement in the orbital frame (T 55a), so that a body's turn about an axis
/// of symmetry is no new configuration; a combination of groups is tried once.
class Recombination {
 public:
  Recombination(const Model& model, double t, const std::vector<bool>& solve_links);
  /// New starts from the taut equilibria in `search` (each at rest in L): every found
  /// combination with one solved link's group replaced by another group of that link, if that
  /// combination is neither found nor tried.
  std::vector<VecX> starts(const EquilibriumSearch& search);

 private:
  // Every link's placement at y, in L: a body's inertia about its centre of mass over its
  // trace, its centre of mass and next attachment point [m]; a tether's frame axes and modes
  // over their sizes (T 55a).
  std::vector<VecX> placements(const VecX& y) const;
  int groupOf(int k, const VecX& placement);  // its group, a new one if none is near

  const Model& model_;
  double t_;
  std::vector<bool> solve_;
  std::vector<std::vector<VecX>> groups_;    // per link: each group's first placement
  std::vector<std::vector<int>> member_;     // per link and group: a distinct equilibrium in it
  std::vector<std::vector<int>> keys_;       // per distinct equilibrium seen: its groups (taut)
  std::vector<int> taut_;                    // the distinct equilibria seen that are taut
  std::set<std::vector<int>> combinations_;  // found or tried
};

}  // namespace tethys::detail
