// `tethys check SCENARIO`: the compiled model, the static equilibrium and the natural time
// scales (estimates), without running.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "commands.hpp"
#include "tethys/errors.hpp"
#include "tethys/time_scales.hpp"

namespace tethys::app {

namespace {

// How a tether's length moves (docs/theory.md 5, 5.1, 5.2).
const char* lengthKind(const TetherModel& tm) {
  if (tm.rateControlled()) return "reel-controlled (rate mode: l and ldot are states)";
  if (tm.tensionControlled()) return "reel-controlled (tension mode: l and ldot are states)";
  return tm.length.isConstant() ? "constant" : "prescribed l(t)";
}

// The integrator a scenario asks for (docs/scenario.md `integrator.method`).
const char* methodName(IntegratorMethod m) {
  switch (m) {
    case IntegratorMethod::kExplicit:
      return "explicit Runge-Kutta (Dormand-Prince 5(4))";
    case IntegratorMethod::kExplicitHigh:
      return "explicit Runge-Kutta (Fehlberg 7(8))";
    case IntegratorMethod::kImplicit:
      return "implicit (ARK4(3)7L[2]SA DIRK)";
    case IntegratorMethod::kAuto:
      return "auto (explicit Dormand-Prince 5(4), implicit once the chain's stiffest mode holds "
             "its steps)";
  }
  return "";
}

// The largest |rate| of a profile over [0, t_end] [unit/s]: on a grid of 2000 intervals and on
// both sides of each breakpoint (a ramp's rate is largest at its ends or on its way).
double largestRate(const Profile& p, double t_end) {
  double largest = 0.0;
  auto at = [&](double t, ProfileSide side) {
    largest = std::max(largest, std::abs(p(t, side).rate));
  };
  for (int i = 0; i <= 2000; ++i) at(t_end * i / 2000.0, ProfileSide::kAfter);
  for (double b : p.breakpoints())
    if (b >= 0.0 && b <= t_end) at(b, ProfileSide::kBefore), at(b, ProfileSide::kAfter);
  return largest;
}

// The pay-out speed a tether's length is set to reach [m/s]: a prescribed profile's largest
// rate; a controlled reel's initial rate, or its tension law's commanded rate if larger.
double payOutSpeed(const TetherSpec& t, double t_end) {
  if (t.reel.mode == ReelMode::kPrescribed) return largestRate(t.length, t_end);
  double v = std::abs(t.reel.initial_rate);
  if (t.reel.law.kind == ReelLawKind::kLinearTension)
    v = std::max(v, largestRate(t.reel.law.linear_tension.commanded_length, t_end));
  return v;
}

// A tension-only tether so light for its pay-out that its slack flag depends on the modes
// (docs/validation.md, "Slack of a light tether"): a longitudinal wave of particle speed
// v_s = T / sqrt(EA rho) takes its static tension T to zero (the tether's impedance), and its
// pay-out changes by more than that. Prints the warning; returns whether there was one.
bool warnOfLightTether(const TetherSpec& t, const TetherEquilibrium& eq, double t_end) {
  const double v_unload = eq.tension_base / std::sqrt(t.ea * t.density);
  const double v_payout = payOutSpeed(t, t_end);
  if (!(v_payout > v_unload)) return false;
  std::printf(
      "warning: tether %s: its static tension at t = 0, %.3g N, is unloaded by a longitudinal "
      "wave of particle speed T / sqrt(EA rho) = %.3g m/s, less than its pay-out speed (%.3g "
      "m/s): expect slack episodes, whose extent (slack_fraction) depends on the number of "
      "longitudinal modes (docs/validation.md, \"Slack of a light tether\"); a bead tether "
      "(model: beads) resolves them segment by segment, at a constant length (docs/scenario.md, "
      "\"Choosing a tether model\")\n",
      eq.name.c_str(), eq.tension_base, v_unload, v_payout);
  return true;
}

}  // namespace

int checkCommand(const std::string& scenario_path, const std::vector<std::string>& sets) {
  Prepared p;
  if (!prepare(scenario_path, sets, p)) return kExitBadInput;
  const LoadedScenario& sc = p.scenario;
  const Model& model = p.model;
  const double P = model.orbit.period();
  std::printf("scenario %s: %s\n", model.name.c_str(), scenario_path.c_str());
  std::printf("orbit: a = %.3f km, e = %.4f, period %.1f s (%.2f min), first link %s\n",
              model.orbit.semiMajorAxis() / 1e3, model.orbit.eccentricity(), P, P / 60,
              model.pinned() ? "pinned to the Keplerian orbit" : "free");
  std::printf("%-3s %-16s %-7s %10s %s\n", "#", "link", "kind", "mass_kg", "coordinates");
  double total = 0.0;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& l = model.links[k];
    const double m = l.initialMass();
    total += m;
    std::string coords;
    if (l.layout.hasRootState()) coords += "position (3), ";
    if (l.isBeads()) {  // (theory.md 15)
      coords += std::to_string(l.tether.beads) +
                " beads (3 positions, 3 velocities each); "
                "length " +
                lengthKind(l.tether);
    } else if (l.isTether()) {
      const auto& mi = l.tether.modal();
      coords += "pitch, roll, " + std::to_string(mi.nx) + " longitudinal + " +
                std::to_string(mi.ny) + " in-plane + " + std::to_string(mi.nz) +
                " out-of-plane modes; length " + lengthKind(l.tether);
    } else {
      coords += "attitude (quaternion, 3 rates)";
      if (l.rigid.deploys_tether >= 0)
        coords += "; deploys " + model.links[l.rigid.deploys_tether].name;
    }
    std::printf("%-3d %-16s %-7s %10.3f %s\n", k + 1, l.name.c_str(), l.kindName(), m,
                coords.c_str());
  }
  std::printf("degrees of freedom: %d (state size %d), total mass %.3f kg\n", model.nvel,
              model.stateSize(), total);
  // Equilibrium stretch and time scales (estimates computed by the library).
  const StaticEstimates est = staticEstimates(sc.spec.system);
  if (!est.equilibrium_error.empty()) {
    std::printf("static equilibrium: %s\n", est.equilibrium_error.c_str());
    return kExitOk;  // the model itself is valid (its own initial state was built)
  }
  for (const TetherEquilibrium& t : est.tethers)
    std::printf(t.estimated
                    ? "tether %s: l = %.1f m, beads starting unstretched; hanging vertically it "
                      "would stretch about %.6g m (tension %.4g N at the root, 3 n^2 l (m_r + rho "
                      "l / 2))\n"
                    : "tether %s: l = %.1f m, static equilibrium stretch %.6g m (tension %.4g N "
                      "at the root)\n",
                t.name.c_str(), t.length, t.stretch_tip, t.tension_base);
  for (const TetherEquilibrium& t : est.tethers)
    for (const LinkSpec& l : sc.spec.system.links)
      if (l.name == t.name && l.tether.tension_only && l.tether.n_longitudinal > 0)
        warnOfLightTether(l.tether, t, sc.spec.simulation.duration);
  std::printf("natural time scales (estimates):\n");
  for (const TimeScale& s : est.scales) std::printf("  %12.3f s  %s\n", s.period, s.what.c_str());
  std::printf("fastest %.3f s (%s), slowest %.1f s (%s)\n", est.scales.front().period,
              est.scales.front().what.c_str(), est.scales.back().period,
              est.scales.back().what.c_str());
  std::printf("simulation: %.1f s (%.2f orbits), output every %.3g s, %s, rtol %.1e, atol %.1e\n",
              sc.spec.simulation.duration, sc.spec.simulation.duration / P,
              sc.spec.simulation.output_interval, methodName(sc.spec.simulation.method),
              sc.spec.simulation.rtol, sc.spec.simulation.atol);
  return kExitOk;
}

}  // namespace tethys::app
