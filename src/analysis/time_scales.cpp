// Static equilibrium and natural time scales for `tethys check` (time_scales.hpp).
#include "tethys/time_scales.hpp"

#include <algorithm>
#include <cmath>

#include "compile/compile.hpp"
#include "tethys/errors.hpp"
#include "tethys/outputs.hpp"

namespace tethys {

namespace {

// The tether's longitudinal and string-mode periods from its equilibrium.
void tetherScales(const Model& model, int k, const TetherOutputs& eq,
                  std::vector<TimeScale>& scales) {
  const LinkModel& l = model.links[k];
  const auto [above, below] = massesAround(model, k);
  const double l0 = l.tether.length0, rho = l.tether.density;
  const double mred = (below > 0 ? above * below / (above + below) : 0.0) + rho * l0 / 3;
  const double T = std::max(eq.tension_base, 1e-12);
  // (a bead tether has both, and its fastest bead's axial mode at 2 c / L: theory.md 15.5)
  const bool beads = l.isBeads();
  const bool axial = beads || l.tether.modal().nx > 0;
  const bool transverse = beads || l.tether.modal().ny + l.tether.modal().nz > 0;
  if (axial)
    scales.push_back(
        {2 * kPi / std::sqrt(l.tether.ea / (l0 * mred)), l.name + " first longitudinal mode"});
  if (beads)
    scales.push_back({kPi * l0 / l.tether.beads / std::sqrt(l.tether.ea / rho),
                      l.name + " fastest bead (axial)"});
  if (transverse)
    scales.push_back({2 * l0 / std::sqrt(T / rho), l.name + " first transverse (string) mode"});
}

}  // namespace

StaticEstimates staticEstimates(const SystemSpec& spec) {
  SystemSpec eq = spec;
  for (auto& l : eq.links)
    if (l.kind == LinkKind::kTether && l.tether.n_longitudinal > 0)
      l.initial.longitudinal_equilibrium = true;
  const Model model = compile(eq);
  StaticEstimates out;
  VecX y;
  try {
    y = initialState(model);
  } catch (const SpecError& e) {
    out.equilibrium_error = e.message();
    return out;
  }
  Workspace ws(model);
  VecX ydot(model.stateSize());
  evaluateDerivative(model, ws, 0.0, y.data(), ydot.data());
  const double n = model.orbit.meanMotion();
  out.scales = {{model.orbit.period(), "orbit"},
                {2 * kPi / (std::sqrt(3.0) * n), "in-plane libration (pitch)"},
                {2 * kPi / (2 * n), "out-of-plane libration (roll)"}};
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& l = model.links[k];
    if (!l.isTether()) {
      const Mat3& I = spec.links[k].rigid.inertia_cm;
      const double r = 3 * (I(1, 1) - I(0, 0)) / I(2, 2);
      if (r > 0)
        out.scales.push_back({2 * kPi / (n * std::sqrt(r)), l.name + " pitch (free body)"});
      continue;
    }
    TetherOutputs to = tetherOutputs(model, ws, k);
    if (l.isBeads()) {  // (unstretched at t = 0: the vertical gravity gradient's tension)
      const double m_r = massesAround(model, k).reduced(model.pinned());
      const double l0 = l.tether.length0;
      to.tension_base = 3.0 * n * n * l0 * (m_r + 0.5 * l.tether.density * l0);
      to.stretch_tip = to.tension_base * l0 / l.tether.ea;
    }
    out.tethers.push_back({l.name, l.tether.length0, to.stretch_tip, to.tension_base, l.isBeads()});
    tetherScales(model, k, to, out.scales);
  }
  std::sort(out.scales.begin(), out.scales.end(),
            [](const TimeScale& a, const TimeScale& b) { return a.period < b.period; });
  return out;
}

}  // namespace tethys
