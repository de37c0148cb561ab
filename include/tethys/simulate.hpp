// Time integration with SUNDIALS ARKODE: explicit adaptive Runge-Kutta (ERKStep), diagonally
// implicit (ARKStep, its Newton iteration solved at order-N cost with the chain's Newton matrix:
// docs/theory.md 14), or `auto`, explicit until the chain is found stiff (14.5). Output at a fixed
// interval from the integrator's dense output; the run stops at profile breakpoints and at any
// failure, keeping everything computed up to then.
#pragma once

#include <functional>
#include <string>

#include <optional>

#include "tethys/checkpoint.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/spec.hpp"

namespace tethys {

struct SimulationResult {
  bool ok = true;
  std::string error;           // empty when ok
  bool stopped_early = false;  // a callback asked to stop (ok stays true: nothing failed)
  double t_start = 0.0;        // [s] where it started (SimulationSpec::start_time, a saved end)
  double t_end = 0.0;          // [s] last time the integrator reached
  double t_last_output = 0.0;  // [s] time of the last output (what the results cover)
  long steps = 0, rhs_evaluations = 0, failed_steps = 0;
  /// The implicit method's Newton iterations and Newton matrix set-ups (0 for explicit ones).
  long newton_iterations = 0, newton_setups = 0;
  /// `auto` (theory.md 14.5): when it went on with the implicit method [s] (negative: it did
  /// not), and the chain's fastest elastic frequency at its last check [rad/s] (0: none made).
  double implicit_from = -1.0;
  /// Why: "stiffness (T 62)", or "the explicit method failed: ..." with its failure (empty: no
  /// switch).
  std::string implicit_reason;
  double fastest_elastic_frequency = 0.0;
  long rebases = 0;         // re-basings of the reference orbit (theory.md 11.6)
  long chart_switches = 0;  // tethers moved to a new chart (theory.md 3.6)
  /// The centre of mass fell below SimulationSpec::reentry_altitude (ok stays true): when
  /// [s] and where (latitude, longitude [rad], NaN without an environment; altitude [m]). After
  /// a separation, the first part whose centre of mass did, named by its root (theory.md 7.4;
  /// empty in one part).
  bool reentered = false;
  std::string reentry_part;
  double reentry_time = 0.0;
  double reentry_latitude = 0.0, reentry_longitude = 0.0, reentry_altitude = 0.0;
  /// The events that fired, in order (theory.md 7.1), and the one whose `stop` ended the run
  /// (empty: none; ok stays true, the run is complete).
  std::vector<FiredEvent> events;
  std::string stopped_by_event;
  /// A run that reached its end time (ok, not stopped by a callback, an event or the reentry):
  /// where it stands, to be continued (simulate's second form; theory.md 7.2).
  std::optional<RunCheckpoint> checkpoint;
  double continued_from = -1.0;  // [s] a continuation: the saved run's end (< 0: a new run)
  double wall_time = 0.0;        // [s]
};

/// An event's change of the model a run goes on with (SimulationCallbacks::model_changed).
struct ModelChange {
  double t = 0.0;                // [s]
  const Model* model = nullptr;  // the model from t on (lives until the next change or the end)
  double energy_j = 0.0;         // [J] its impulsive change of the balanced energy (T 71)
  /// [kg m^2/s] its change of the angular momentum about Earth's centre, P axes (a cut within a
  /// tether's fit, T 73; 0 for the others)
  Vec3 angular_momentum = Vec3::Zero();
  /// The state at t just before the change (of the model until then) and just after it (of
  /// `model`): a row of each closes the energy balance's integral at the change. Null at a
  /// continuation's start.
  const double* y_before = nullptr;
  const double* y_after = nullptr;
};

struct SimulationCallbacks {
  /// Called at t = 0 and at every output time with the interpolated state. Return false to stop.
  std::function<bool(double t, const double* y)> output;
  /// Called after every internal step (progress reporting, interruption). Return false to stop
  /// after this step. Optional.
  std::function<bool(double t)> step;
  /// Called when an event changes the model the run goes on with (a lock, an unlock, a `set`,
  /// a release or a cut: theory.md 7.3-7.4), and at the start of a continuation of a run whose
  /// model was changed: the outputs from t on are of the change's model (energy_j 0 and no
  /// states at a continuation's start). Optional; without it, outputs evaluated with the
  /// original model miss the change.
  std::function<void(const ModelChange& change)> model_changed;
};

/// loads: the user's loads; control: the control law of the model's controlled actuators
/// (dynamics.hpp). An OutputTable row evaluated for this run needs a Workspace with the same two.
SimulationResult simulate(const Model& model, const SimulationSpec& sim, const VecX& y0,
                          const SimulationCallbacks& callbacks, const LoadFunction& loads = {},
                          const ControlFunction& control = {});
/// Continues a run from its checkpoint to sim.duration (counted from t = 0, as the saved run's):
/// the first output is the saved run's last (at from.t), then those after it. With the same
/// model, settings and events, and an explicit method, the outputs are the unsplit run's to the
/// bit (theory.md 7.2). A checkpoint that does not fit (sizes, events, method, a duration not
/// after from.t) is refused: result.ok false, result.error saying why, no output.
SimulationResult simulate(const Model& model, const SimulationSpec& sim, const RunCheckpoint& from,
                          const SimulationCallbacks& callbacks, const LoadFunction& loads = {},
                          const ControlFunction& control = {});

}  // namespace tethys
