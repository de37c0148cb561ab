#include "reduced_dumbbell.hpp"

#include "paper_systems.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys::testing {

SystemSpec reeledDumbbell(ReelMode mode, double l0) {
  SystemSpec s = stss3(l0, 0, FirstLinkMode::kPinned);
  s.links[0].rigid.inertia_cm = Vec3(1e6, 8e6, 8e6).asDiagonal();
  s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  s.links[1].tether.density = 1e-5;
  s.links[1].tether.damping = 0.0;
  s.links[2].rigid.center_of_mass.setZero();
  s.links[2].rigid.inertia_cm = 100.0 * Mat3::Identity();
  ReelSpec& reel = s.links[1].tether.reel;
  reel.mode = mode;
  reel.max_length = 1e5;
  reel.min_length = 10.0;
  return s;
}

SystemSpec trackingDumbbell(double l0, double reference) {
  SystemSpec s = reeledDumbbell(ReelMode::kTension, l0);
  s.links[1].tether.density = 1e-7;
  ReelSpec& reel = s.links[1].tether.reel;
  reel.min_length = 100.0;
  reel.law.kind = ReelLawKind::kTracking;
  reel.law.tracking.reference = Profile::constant(reference);
  reel.law.tracking.length_gain = 2.0;
  reel.law.tracking.rate_gain = 1.0;
  return s;
}

TethysPlanar tethysRun(const SystemSpec& s, double duration, const ControlFunction& law) {
  const Model model = compile(s);
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = duration;
  sim.rtol = sim.atol = 1e-10;
  Workspace ws(model, {}, law);
  TethysPlanar out;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    VecX d(model.stateSize());
    evaluateDerivative(model, ws, t, y, d.data());
    const Libration lib = libration(ws.link(1), ws.referenceOrbit());
    out.end = Planar{ws.link(1).length, ws.link(1).length_rate, lib.pitch, lib.pitch_rate};
    return true;
  };
  const SimulationResult r = simulate(model, sim, initialState(model), cb, {}, law);
  out.ok = r.ok;
  out.error = r.error;
  return out;
}

}  // namespace tethys::testing
