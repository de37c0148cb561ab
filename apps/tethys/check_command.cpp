// `tethys check SCENARIO`: the compiled model, the static equilibrium and the natural time
// scales (estimates), without running.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "commands.hpp"
#include "tethys/errors.hpp"
#include "tethys/outputs.hpp"

namespace tethys::app {

int checkCommand(const std::string& scenario_path, const std::vector<std::string>& sets) {
  Prepared p;
  if (!prepare(scenario_path, sets, p)) return kExitBadInput;
  const LoadedScenario& sc = p.scenario;
  const Model& model = p.model;
  const double n = model.orbit.meanMotion(), P = model.orbit.period();
  std::printf("scenario %s: %s\n", model.name.c_str(), scenario_path.c_str());
  std::printf("orbit: a = %.3f km, e = %.4f, period %.1f s (%.2f min), first link %s\n",
              model.orbit.semiMajorAxis() / 1e3, model.orbit.eccentricity(), P, P / 60,
              model.pinned() ? "pinned to the Keplerian orbit" : "free");
  std::printf("%-3s %-16s %-7s %10s %s\n", "#", "link", "kind", "mass_kg", "coordinates");
  double total = 0.0;
  std::vector<double> masses;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& l = model.links[k];
    double m = l.isTether() ? l.tether.density * l.tether.length0 : l.rigid.mass;
    masses.push_back(m);
    total += m;
    std::string coords;
    if (l.layout.hasRootState()) coords += "position (3), ";
    if (l.isTether()) {
      const auto& mi = l.tether.modal();
      coords += "pitch, roll, " + std::to_string(mi.nx) + " longitudinal + " +
                std::to_string(mi.ny) + " in-plane + " + std::to_string(mi.nz) +
                " out-of-plane modes; length " +
                (l.tether.length.isConstant() ? "constant" : "prescribed l(t)");
    } else {
      coords += "attitude (quaternion, 3 rates)";
      if (l.rigid.deploys_tether >= 0)
        coords += "; deploys " + model.links[l.rigid.deploys_tether].name;
    }
    std::printf("%-3d %-16s %-7s %10.3f %s\n", k + 1, l.name.c_str(),
                l.isTether() ? "tether" : "rigid", m, coords.c_str());
  }
  std::printf("degrees of freedom: %d (state size %d), total mass %.3f kg\n", model.nvel,
              model.stateSize(), total);
  // Equilibrium stretch and time scales.
  SystemSpec eq = sc.spec.system;
  for (auto& l : eq.links)
    if (l.kind == LinkKind::kTether && l.tether.n_longitudinal > 0)
      l.initial.longitudinal_equilibrium = true;
  const Model meq = compile(eq);
  VecX yeq;
  try {
    yeq = initialState(meq);
  } catch (const SpecError& e) {
    std::printf("static equilibrium: %s\n", e.message().c_str());
    return kExitOk;  // the model itself is valid (its own initial state was built)
  }
  Workspace ws(meq);
  VecX yd(meq.stateSize());
  evaluateDerivative(meq, ws, 0.0, yeq.data(), yd.data());
  std::vector<std::pair<double, std::string>> scales = {
      {P, "orbit"},
      {2 * kPi / (std::sqrt(3.0) * n), "in-plane libration (pitch)"},
      {2 * kPi / (2 * n), "out-of-plane libration (roll)"}};
  for (int k = 0; k < meq.numLinks(); ++k) {
    const LinkModel& l = meq.links[k];
    if (!l.isTether()) {
      const Mat3& I = sc.spec.system.links[k].rigid.inertia_cm;
      const double r = 3 * (I(1, 1) - I(0, 0)) / I(2, 2);
      if (r > 0) scales.push_back({2 * kPi / (n * std::sqrt(r)), l.name + " pitch (free body)"});
      continue;
    }
    const TetherOutputs to = tetherOutputs(meq, ws, k);
    double above = 0, below = 0;
    for (int j = 0; j < meq.numLinks(); ++j) (j < k ? above : below) += j == k ? 0 : masses[j];
    const double l0 = l.tether.length0, rho = l.tether.density;
    const double mred = (below > 0 ? above * below / (above + below) : 0.0) + rho * l0 / 3;
    std::printf(
        "tether %s: l = %.1f m, static equilibrium stretch %.6g m (tension %.4g N at the root)\n",
        l.name.c_str(), l0, to.stretch_tip, to.tension_base);
    if (l.tether.modal().nx > 0)
      scales.push_back(
          {2 * kPi / std::sqrt(l.tether.ea / (l0 * mred)), l.name + " first longitudinal mode"});
    const double T = std::max(to.tension_base, 1e-12);
    if (l.tether.modal().ny + l.tether.modal().nz > 0)
      scales.push_back({2 * l0 / std::sqrt(T / rho), l.name + " first transverse (string) mode"});
  }
  std::sort(scales.begin(), scales.end());
  std::printf("natural time scales (estimates):\n");
  for (const auto& s : scales) std::printf("  %12.3f s  %s\n", s.first, s.second.c_str());
  std::printf("fastest %.3f s (%s), slowest %.1f s (%s)\n", scales.front().first,
              scales.front().second.c_str(), scales.back().first, scales.back().second.c_str());
  std::printf("simulation: %.1f s (%.2f orbits), output every %.3g s, %s, rtol %.1e, atol %.1e\n",
              sc.spec.simulation.duration, sc.spec.simulation.duration / P,
              sc.spec.simulation.output_interval,
              sc.spec.simulation.method == IntegratorMethod::kImplicit ? "implicit (ARK DIRK)"
                                                                       : "explicit Runge-Kutta",
              sc.spec.simulation.rtol, sc.spec.simulation.atol);
  return kExitOk;
}

}  // namespace tethys::app
