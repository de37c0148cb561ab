// Embedding tethys: load a scenario, add a controller through the load function, run one orbit
// with and without it, and compare. The controller damps the subsatellite's motion relative to
// the station as seen in the rotating orbital frame,
//   F = -c [(Ddot_sub - Ddot_station) - w_orbit x (D_sub - D_station)],
// applied to the subsatellite, and -F to the station (internal to the system; with a pinned
// station, whose orbit is prescribed, the prescribed motion takes the reaction).
// Usage: embed_controller SCENARIO.yaml [gain c, N s/m = 2]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "tethys/dynamics.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace {

// Velocity of the last link's origin relative to the first's, in the rotating orbital frame of
// the reference orbit (expressed in P) [m/s]. Positions and velocities must be current.
tethys::Vec3 relativeVelocityInOrbitFrame(const tethys::Workspace& ws) {
  const tethys::LinkView sub = ws.link(ws.model().numLinks() - 1);
  const tethys::LinkView station = ws.link(0);
  const tethys::OrbitState& o = ws.referenceOrbit();
  const tethys::Vec3 w_orbit = o.r.cross(o.v) / o.r.squaredNorm();  // [rad/s]
  return (sub.velocity_rel - station.velocity_rel) -
         w_orbit.cross(sub.origin_rel - station.origin_rel);
}

struct Run {
  tethys::SimulationResult result;
  double mean_speed = 0.0;   // [m/s] time average of |relative velocity| over the outputs
  double final_speed = 0.0;  // [m/s] at the end
};

Run runOneOrbit(const tethys::Model& model, tethys::SimulationSpec sim,
                const tethys::LoadFunction& control) {
  sim.duration = model.orbit.period();  // [s] one orbit
  tethys::Workspace ws(model);
  Run run;
  int samples = 0;
  tethys::SimulationCallbacks callbacks;
  callbacks.output = [&](double t, const double* y) {
    tethys::computePositions(model, ws, t, y);
    tethys::computeVelocities(model, ws, y);
    run.final_speed = relativeVelocityInOrbitFrame(ws).norm();
    run.mean_speed += run.final_speed;
    ++samples;
    return true;
  };
  run.result = tethys::simulate(model, sim, tethys::initialState(model), callbacks, control);
  run.mean_speed /= std::max(samples, 1);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [gain N s/m]\n", argv[0]);
    return 2;
  }
  const double gain = argc > 2 ? std::atof(argv[2]) : 2.0;  // [N s/m]
  try {
    const tethys::LoadedScenario scenario = tethys::loadScenario(argv[1]);
    const tethys::Model model = tethys::compileScenario(scenario);
    const int sub = model.numLinks() - 1;
    // Called inside every state-derivative evaluation, after the kinematics; it must not
    // allocate.
    const tethys::LoadFunction control = [gain, sub](double, const tethys::Model&,
                                                     const tethys::Workspace& ws,
                                                     std::vector<tethys::LinkLoads>& loads) {
      const tethys::Vec3 f = -gain * relativeVelocityInOrbitFrame(ws);  // [N]
      loads[sub].force = f;
      loads[0].force = -f;
    };
    const Run free_run = runOneOrbit(model, scenario.spec.simulation, {});
    const Run controlled = runOneOrbit(model, scenario.spec.simulation, control);
    if (!free_run.result.ok || !controlled.result.ok) {
      std::fprintf(stderr, "run failed: %s %s\n", free_run.result.error.c_str(),
                   controlled.result.error.c_str());
      return 3;
    }
    std::printf("one orbit (%.0f s), %d links, damping gain %g N s/m\n", controlled.result.t_end,
                model.numLinks(), gain);
    std::printf("relative speed in the orbital frame, mean: %.6g m/s free, %.6g m/s controlled\n",
                free_run.mean_speed, controlled.mean_speed);
    std::printf("relative speed in the orbital frame, end: %.6g m/s free, %.6g m/s controlled\n",
                free_run.final_speed, controlled.final_speed);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
