// simulate(): the run loop over integration segments, and the checks that stop a run.
#include "tethys/simulate.hpp"
#include "integrate/rebase_reference.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <type_traits>

#include "chain/passes.hpp"
#include "chain/rate_jumps.hpp"
#include "chain/stop_checks.hpp"
#include "compile/compile.hpp"
#include "compile/state_names.hpp"
#include "integrate/events.hpp"
#include "integrate/model_changes.hpp"
#include "integrate/separation.hpp"
#include "integrate/steppers.hpp"
#include "integrate/stiffness.hpp"
#include "mechanics/links.hpp"
#include "mechanics/tether_chart.hpp"
#include "outputs/place.hpp"
#include "tethys/errors.hpp"
#include "tethys/invariants.hpp"

namespace tethys {

namespace {

using detail::check;

struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
using OwnedVector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;

// A serial N_Vector of n entries, with values from `values` (n of them) if not null.
OwnedVector newVector(int n, const double* values, SUNContext ctx) {
  OwnedVector v(N_VNew_Serial(n, ctx));
  if (!v) throw detail::SundialsError("N_VNew_Serial failed (out of memory)");
  if (values) std::copy(values, values + n, N_VGetArrayPointer(v.get()));
  return v;
}

// One run: the integration segments between the profiles' breakpoints, the outputs from the
// dense output, the restarts at breakpoints (with their velocity jumps) and the stop checks.
class Run {
 public:
  /// y0: the state at the start, or a saved run's y_step to continue from (theory.md 7.2;
  /// `from`, else null).
  Run(const Model& model, const SimulationSpec& sim, const SimulationCallbacks& cb,
      const LoadFunction& loads, const ControlFunction& control, SUNContext ctx, const VecX& y0,
      const RunCheckpoint* from)
      : model_(std::make_shared<const Model>(from ? detail::replayChanges(model, from->changes)
                                                  : detail::latchedAt(model, y0.data()))),
        sim_(sim),
        cb_(cb),
        ws_(*model_, loads, control),
        data_(),
        ctx_(ctx) {
    newState(y0);  // (of the model's size: simulate checked it)
    data_.model = model_.get();
    data_.ws = &ws_;
    data_.rtol = sim.rtol;
    data_.atol = sim.atol;
    t_ = from ? from->t_step : sim.start_time;
    result_.t_start = from ? from->t : sim.start_time;
    if (!from) {  // (the outputs on the grid k output_interval after the start)
      k_out_ = static_cast<long>(std::floor(t_ / sim.output_interval)) + 1;
      next_rebase_check_ = next_reentry_check_ = t_;
    }
    // A new run's on/off thrusters take their first sample under the run's control law (T 80a).
    if (!from) detail::sampleThrusters(*model_, ws_, t_, N_VGetArrayPointer(y_));
    // `auto` with a bead tether starts implicit: its springs' axial modes (2 c / L) are far
    // above the motion, and the explicit method would resolve their vibration (theory.md 15.5).
    const bool beads_from_start = !from && sim.method == IntegratorMethod::kAuto &&
                                  std::any_of(model.links.begin(), model.links.end(),
                                              [](const LinkModel& lm) { return lm.isBeads(); });
    newStepper(from ? from->implicit
                    : sim.method == IntegratorMethod::kImplicit || beads_from_start);
    if (beads_from_start) {
      result_.implicit_from = t_;
      result_.implicit_reason = "a bead tether (theory.md 15.5)";
    }
    if (sim.method == IntegratorMethod::kAuto)
      monitor_ = std::make_unique<detail::StiffnessMonitor>(*model_);
    // (a reel's ends are events, theory.md 5.5, and a switched current's off and on, T 83a)
    if (!sim.events.empty() || !detail::reelEvents(model).empty())
      events_ = std::make_unique<detail::EventMonitor>(*model_, sim.events, model, loads, control);
    segmentsFrom(t_);
    check(enterSegment(), "SetStopTime");
    from_ = from;
    if (from) {
      changes_ = from->changes;
      resumeFrom(*from);
    }
    if (from && cb_.model_changed && !changes_.empty()) {
      ModelChange c;
      c.t = from->t;
      c.model = model_.get();
      cb_.model_changed(c);
    }
  }

  SimulationResult run() {
    if (from_)  // (its first row: the saved end's)
      keep_going_ = !cb_.output || cb_.output(from_->t, from_->y.data());
    else
      start();
    while (keep_going_ && t_ < sim_.duration && step()) {
    }
    if (result_.error.empty() && keep_going_ && t_ >= sim_.duration) end();
    stepper_->stats(result_);
    result_.t_end = std::min(t_, sim_.duration);
    result_.stopped_early = result_.error.empty() && !keep_going_ && !result_.reentered &&
                            result_.stopped_by_event.empty();
    result_.ok = result_.error.empty();
    if (!result_.ok || !keep_going_) result_.checkpoint.reset();
    return result_;
  }

 private:
  // The state vectors for the state y (of the run's model; theory.md 7.4: a release changes
  // its size).
  void newState(const VecX& y) {
    const int n = static_cast<int>(y.size());
    y_owner_ = newVector(n, y.data(), ctx_);
    yout_owner_ = newVector(n, nullptr, ctx_);
    y_ = y_owner_.get();
    yout_ = yout_owner_.get();
  }
  // A new integrator from (t_, y_) for the run's model (the explicit or the implicit method).
  void newStepper(bool implicit) {
    if (implicit)
      stepper_ = std::make_unique<detail::ImplicitStepper>(ctx_, y_, &data_, sim_, t_);
    else
      stepper_ = std::make_unique<detail::ExplicitStepper>(ctx_, y_, &data_, sim_, t_);
  }

  // A new run's first output and checks at its start t_ (0, or a saved state's time: a new
  // phase, docs/scenario.md "initial").
  void start() {
    const double t0 = t_;
    keep_going_ = output(t0, N_VGetArrayPointer(y_));
    result_.error = detail::stateProblem(*model_, t0, N_VGetArrayPointer(y_));
    if (!result_.error.empty()) keep_going_ = false;
    if (keep_going_ && !switchCharts()) keep_going_ = false;  // a tether that starts near it
    if (keep_going_ && sim_.reentry_altitude > 0.0) {
      const double h0 = lowestPart(t0, N_VGetArrayPointer(y_)).place.altitude;
      if (!(h0 > sim_.reentry_altitude)) {
        std::ostringstream s;
        s << "the centre of mass starts at altitude " << h0 / 1e3
          << " km, not above the reentry altitude " << sim_.reentry_altitude / 1e3
          << " km (simulation.reentry_altitude_km)";
        result_.error = s.str();
        keep_going_ = false;
      }
    }
    // (an event that changes the model there: the others are looked at again with it)
    while (keep_going_ && events_) {
      std::vector<FiredEvent> fired = events_->start(t0, N_VGetArrayPointer(y_));
      const bool changed = !fired.empty() && fired.back().changed_model;
      if (changed && (!changeModel(fired.back()) || !slipsAtOnce(fired))) keep_going_ = false;
      if (!take(fired) || !changed) break;
    }
  }

  // The run has reached its end time (theory.md 7.2): the state there (the dense output's
  // within the last step; after the velocity jump of a breakpoint there), its output if the
  // interval does not divide the duration, and the checkpoint from the last step's start.
  void end() {
    const double t_end = sim_.duration, dt_out = sim_.output_interval;
    const int n = model_->stateSize();
    VecX y_end(n);
    if (t_ > t_end) {
      if (stepper_->dky(t_end, yout_) < 0) {
        result_.error = "dense output failed at the end, t = " + std::to_string(t_end) + " s";
        return;
      }
      std::copy(N_VGetArrayPointer(yout_), N_VGetArrayPointer(yout_) + n, y_end.data());
    } else {
      std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + n, y_end.data());
      if (end_is_breakpoint_) detail::applyRateJumps(*model_, ws_, t_end, y_end.data());
    }
    if ((k_out_ - 1) * dt_out < t_end * (1.0 - 1e-14) && !output(t_end, y_end.data())) return;
    if (!last_step_start_) return;  // (no step was taken: nothing to continue)
    result_.checkpoint = std::move(*last_step_start_);
    result_.checkpoint->t = t_end;
    result_.checkpoint->y = std::move(y_end);
  }

  // Before a step that may reach the end time: the run as it stands, to be continued from.
  void saveStepStart() {
    RunCheckpoint& c = last_step_start_.emplace();
    const double* y = N_VGetArrayPointer(y_);
    c.t_step = t_;
    c.y_step = Eigen::Map<const VecX>(y, model_->stateSize());
    c.h_step = stepper_->nextStep();
    c.step_error = stepper_->stepError();
    c.first_step = stepper_->firstStep();
    c.implicit = stepper_->implicit();
    c.implicit_from = result_.implicit_from;
    c.implicit_reason = result_.implicit_reason;
    c.next_output = k_out_;
    c.steps_taken = steps_taken_;
    c.next_rebase_check = next_rebase_check_;
    c.next_reentry_check = next_reentry_check_;
    if (events_) c.events = events_->progress();
    if (monitor_) c.stiffness = monitor_->progress();
    c.changes = changes_;
  }

  // A continuation (theory.md 7.2): the integrator, the outputs, the checks and the events as
  // they stood at the start of the saved run's last step, which is taken again; what falls at
  // or before the saved run's end (result_.continued_from: outputs, events) was that run's.
  void resumeFrom(const RunCheckpoint& c) {
    check(stepper_->resume(c.h_step, c.step_error, c.first_step), "SetInitStep");
    result_.implicit_from = c.implicit_from;
    result_.implicit_reason = c.implicit_reason;
    k_out_ = c.next_output;
    steps_taken_ = c.steps_taken;
    next_rebase_check_ = c.next_rebase_check;
    next_reentry_check_ = c.next_reentry_check;
    if (events_) events_->restore(c.events);
    if (monitor_) monitor_->restore(c.stiffness);
    result_.continued_from = c.t;
  }

  // The segments are the model's, whatever the duration: a run takes the same steps up to its
  // end as a longer one (theory.md 7.2); it ends on a breakpoint only if one is there.
  void segmentsFrom(double t) {
    stops_.clear();
    next_stop_ = 0;
    end_is_breakpoint_ = false;
    for (double b : model_->breakpoints()) {
      if (b > t) stops_.push_back(b);
      if (b == sim_.duration) end_is_breakpoint_ = true;
    }
    // The sampled laws' and on/off thrusters' sample times k T after t, up to the first at or
    // after the end (so that a shorter run's stops are a longer one's: T 78b, T 80a; validated
    // to at most limits::kMaxOutputRows of them), and the ends of the pulses under way.
    for (const double T : detail::samplePeriods(*model_))
      for (double k = std::floor(t / T) + 1.0;; k += 1.0) {
        stops_.push_back(k * T);
        if (k * T >= sim_.duration) break;
      }
    detail::pulseEndsAfter(*model_, t, N_VGetArrayPointer(y_), stops_);
    std::sort(stops_.begin(), stops_.end());
    stops_.erase(std::unique(stops_.begin(), stops_.end()), stops_.end());
  }
  // The pulses a sample at t_ just fixed end before the next stops: theirs join them.
  void addPulseStops() {
    std::vector<double> ends;
    detail::pulseEndsAfter(*model_, t_, N_VGetArrayPointer(y_), ends);
    for (const double e : ends) {
      const auto at = std::lower_bound(stops_.begin() + next_stop_, stops_.end(), e);
      if (at == stops_.end() || *at != e) stops_.insert(at, e);
    }
  }

  // The segment from t_ to the next breakpoint (none: no stop, +inf, which also clears the
  // last breakpoint's stop).
  int enterSegment() {
    const double end =
        next_stop_ < stops_.size() ? stops_[next_stop_] : std::numeric_limits<double>::infinity();
    data_.segment_end = end;
    return stepper_->stopTime(end);
  }
  // Where the next evolve aims: the next breakpoint, or an orbit on (what ARKODE's first-step
  // estimate is bounded by: the same for every duration).
  double evolveTarget() const {
    return next_stop_ < stops_.size() ? stops_[next_stop_] : t_ + model_->orbit.period();
  }
  // Every output goes through here, so the result knows what its outputs cover.
  // (A continuation's outputs at or before the saved run's end were that run's.)
  bool output(double t, const double* state) {
    if (t <= result_.continued_from) return true;
    result_.t_last_output = t;
    return !cb_.output || cb_.output(t, state);
  }

  // One internal step, its outputs and checks; false when the run must stop.
  bool step() {
    const double h_next = stepper_->nextStep();
    if (!(h_next > 0.0) || t_ + h_next >= sim_.duration) saveStepStart();
    const bool may_fall_back = monitor_ && result_.implicit_from < 0.0;
    if (may_fall_back) {  // the state this step starts from, for `auto` to go back to
      const double* y = N_VGetArrayPointer(y_);
      step_start_.assign(y, y + model_->stateSize());
      t_step_start_ = t_;
    }
    const int flag = stepper_->evolve(evolveTarget(), y_, &t_);
    if (flag < 0) {
      std::ostringstream s;
      s << "integrator failed at t = " << t_ << " s (ARKODE flag " << flag << ")"
        << failureReason(flag);
      if (may_fall_back && fallBackToImplicit(flag)) {  // `auto`: implicit, from the step's start
        result_.implicit_reason = "the explicit method failed: " + s.str();
        std::copy(step_start_.begin(), step_start_.end(), N_VGetArrayPointer(y_));
        t_ = t_step_start_;
        return switchToImplicit();
      }
      if (result_.implicit_from >= 0.0)
        s << " (the implicit method, from t = " << result_.implicit_from << " s, for "
          << result_.implicit_reason << ")";
      if (ws_.data().bad_command_link >= 0) {
        const ActuatorCommand& c = ws_.data().commands[ws_.data().bad_command_link];
        const char* what = !std::isfinite(c.reel_rate)    ? "reel rate"
                           : !std::isfinite(c.reel_force) ? "reel force"
                           : !std::isfinite(c.current)    ? "current"
                                                          : "offset";
        s << ": the control law's " << what << " command for '"
          << model_->links[ws_.data().bad_command_link].name << "' is not finite";
      }
      result_.error = s.str();
      return false;
    }
    const bool at_breakpoint = flag == ARK_TSTOP_RETURN;
    changed_ = false;
    if (reentered() || !eventsInStep(at_breakpoint)) return false;
    const double t_end = sim_.duration;
    if (++steps_taken_ >= sim_.max_steps && t_ < t_end) {  // (one step per evolve)
      std::ostringstream s;
      s << "stopped at t = " << t_ << " s after " << steps_taken_
        << " steps, its limit (simulation.integrator.max_steps): the step is " << stepDiagnosis();
      result_.error = s.str();
      outputsUpTo(false);
      return false;
    }
    if (changed_) {  // (the step ended at the event: its outputs and checks are done)
      if (cb_.step && !cb_.step(t_)) keep_going_ = false;
      return true;
    }
    // (Past the end the state is the continuation's to judge, and its work after the step.)
    const std::string problem =
        t_ <= t_end ? detail::stateProblem(*model_, t_, N_VGetArrayPointer(y_)) : std::string();
    // (An output at a breakpoint is written after its jump; the end's, by end().)
    if (!outputsUpTo(std::min(t_, t_end), at_breakpoint && t_ <= t_end)) return false;
    if (cb_.step && !cb_.step(std::min(t_, t_end))) keep_going_ = false;
    if (!problem.empty()) {
      std::ostringstream s;
      s << "stopped at t = " << t_ << " s: " << problem;
      result_.error = s.str();
      return false;
    }
    if (t_ >= t_end) return true;
    if (at_breakpoint && !restart()) return false;
    return switchCharts() && rebaseIfDeviated() && switchIfStiff();
  }

  // What a failed step says of itself (ARKODE's flags: arkode.h): the derivative that was not
  // finite and where, or the step it had fallen to and the coordinate whose error held it, with
  // what to try.
  std::string failureReason(int flag) {
    std::ostringstream s;
    const bool rhs_failed = flag == ARK_RHSFUNC_FAIL || flag == ARK_FIRST_RHSFUNC_ERR ||
                            flag == ARK_REPTD_RHSFUNC_ERR || flag == ARK_UNREC_RHSFUNC_ERR;
    if (rhs_failed && data_.nonfinite_entry >= 0) {
      s << ": the state derivative was not finite";
      if (data_.nonfinite_link >= 0)
        s << " from the terms of link '" << model_->links[data_.nonfinite_link].name
          << "' (its loads, its state, its environment)";
      else
        s << " (first in " << detail::stateEntryName(*model_, data_.nonfinite_entry) << ")";
      s << " at t = " << data_.nonfinite_t
        << " s: a load or command that is not finite, or a state beyond what the model "
           "describes (a length or stretch near zero, rates far beyond its modes')";
      return s.str();
    }
    if (flag == ARK_TOO_MUCH_ACC)
      return ": the tolerances ask for more than double precision can give "
             "(simulation.integrator.rtol and atol)";
    return ": the step fell to " + stepDiagnosis();
  }

  // "h s, held by the error in <entry>[; tether 'X' is slack there, ...][; a stiff system ...]":
  // the step the integrator is at and what holds it, from its last attempt's error estimate.
  std::string stepDiagnosis() {
    std::ostringstream s;
    const int entry = stepper_->largestErrorEntry();
    s << stepper_->currentStep() << " s";
    if (entry >= 0) {
      s << ", held by the error in " << detail::stateEntryName(*model_, entry);
      s << slackNote(detail::stateEntryLink(*model_, entry));
    }
    if (sim_.method != IntegratorMethod::kImplicit && result_.implicit_from < 0.0)
      s << "; a stiff system (a taut, light or short tether's vibration) runs with "
           "simulation.integrator.method: implicit";
    return s.str();
  }

  // "; tether 'X' is slack, over N % of its L m" when link k is a tether with strain that is not
  // positive somewhere at the present state (a slack boundary holds explicit steps); else "".
  std::string slackNote(int k) const {
    if (k < 0 || model_->links[k].kind != LinkKind::kTether ||
        model_->links[k].tether.modal().nx == 0)
      return {};
    const LinkModel& lm = model_->links[k];
    const double* y = N_VGetArrayPointer(y_);
    const double l = tetherLength(lm, t_, y).value;
    const double share = detail::slackFraction(lm.tether.modal(), lm.layout.modal.of(y), l);
    if (!(share > 0.0)) return {};
    std::ostringstream s;
    s << "; tether '" << lm.name << "' is slack there, over " << 100.0 * share << " % of its " << l
      << " m";
    return s.str();
  }

  // The events that fired in the step just taken (theory.md 7.1); false when one stopped the
  // run (its outputs up to the firing and one at it written). One that changed the model
  // (theory.md 7.3) takes the run back to its time, which goes on from there with the new model
  // (changed_ is then set; a breakpoint the step had reached is not reached).
  bool eventsInStep(bool at_breakpoint) {
    if (!events_) return true;
    const double t0 = t_ - stepper_->lastStep();
    std::vector<FiredEvent> fired = events_->step(t0, t_, N_VGetArrayPointer(y_), denseState());
    // (after the end, the next run's)
    std::erase_if(fired, [&](const FiredEvent& f) { return f.time > sim_.duration; });
    if (fired.empty()) return true;
    if (fired.back().changed_model) return changeInStep(fired, at_breakpoint);
    if (!fired.back().stopped || fired.back().time <= result_.continued_from) return take(fired);
    const double t_stop = fired.back().time;
    if (!outputsUpTo(t_stop, true)) return take(fired);
    if (t_stop < t_) {
      if (stepper_->dky(t_stop, yout_) < 0) {
        result_.error = "dense output failed at the event '" + fired.back().name +
                        "', t = " + std::to_string(t_stop) + " s";
        return take(fired);
      }
      if (keep_going_) output(t_stop, N_VGetArrayPointer(yout_));
    } else if (keep_going_) {
      output(t_stop, N_VGetArrayPointer(y_));
    }
    return take(fired);
  }

  // The last of `fired` changes the model at its time t_e within the step: the outputs before
  // t_e from the step, the state there (after a breakpoint's jump if the step ended on one at
  // t_e), the change with its velocity jump, an output at t_e if one falls there, and the
  // integrator restarted at t_e. False if the run must stop.
  bool changeInStep(std::vector<FiredEvent>& fired, bool at_breakpoint) {
    const double t_e = fired.back().time;
    if (!outputsUpTo(t_e, true)) {
      take(fired);
      return false;
    }
    double* y = N_VGetArrayPointer(y_);
    if (t_e < t_) {
      if (stepper_->dky(t_e, yout_) < 0) {
        result_.error = "dense output failed at the event '" + fired.back().name +
                        "', t = " + std::to_string(t_e) + " s";
        take(fired);
        return false;
      }
      std::copy(N_VGetArrayPointer(yout_), N_VGetArrayPointer(yout_) + model_->stateSize(), y);
      t_ = t_e;
    } else if (at_breakpoint) {  // (the breakpoint's own jump first)
      ++next_stop_;
      detail::applyRateJumps(*model_, ws_, t_, y);
    }
    if (!changeModel(fired.back())) {
      take(fired);
      return false;
    }
    y = N_VGetArrayPointer(y_);  // (a release made a new state vector)
    changed_ = true;
    if (fired.back().stopped) {  // (its last output is there, after the change)
      if (keep_going_) output(t_, y);
      take(fired);
      return false;
    }
    if (!slipsAtOnce(fired)) {
      take(fired);
      return false;
    }
    y = N_VGetArrayPointer(y_);
    if (!take(fired)) return false;
    const double dt_out = sim_.output_interval;
    while (keep_going_ && k_out_ * dt_out <= t_ * (1.0 + 1e-14)) {  // (an output at t_e)
      if (!output(std::min(k_out_ * dt_out, sim_.duration), y)) keep_going_ = false;
      ++k_out_;
    }
    const std::string problem = detail::stateProblem(*model_, t_, y);
    if (!problem.empty()) {
      result_.error = "stopped at t = " + std::to_string(t_) + " s: " + problem;
      return false;
    }
    return restartStepper(false, " after an event's change of the model");
  }

  // The event's actions that change the model, in order, at (t_, y_): each with its velocity
  // jump (its energy change recorded in `f`), a release or a cut with the state carried to the
  // new layout (theory.md 7.4, with a new integrator for it); then the run's parts go on with
  // the new model.
  bool changeModel(FiredEvent& f) {
    const int n0 = model_->stateSize();
    const VecX before = Eigen::Map<const VecX>(N_VGetArrayPointer(y_), n0);
    VecX state = before;
    std::shared_ptr<const Model> m = model_;
    for (EventAction a : f.actions) {
      if (!a.changesModel()) continue;
      const int cut = a.cutsWithin() ? m->linkIndex(a.link) : -1;
      if (cut >= 0 && m->links[cut].isTether())  // (a cut within: the pieces' lengths, T 73)
        a.length_at_cut = tetherLength(m->links[cut], t_, state.data()).value;
      std::shared_ptr<const Model> next;
      try {
        next = std::make_shared<const Model>(detail::changedModel(*m, a, t_));
      } catch (const SpecError& e) {
        std::ostringstream s;
        s << "the event '" << f.name << "' at t = " << t_ << " s cannot " << actionName(a.kind)
          << ": " << e.what();
        result_.error = s.str();
        return false;
      }
      if (a.separates()) {  // (the state's layout changes; a cut stops its length)
        double energy = 0.0;
        Vec3 angular_momentum;
        state = detail::separatedState(*m, *next, t_, state.data(), energy, angular_momentum);
        f.energy_change += energy;
        f.angular_momentum_change += angular_momentum;
      } else {
        if (a.hold_length > 0.0)  // (a reel's end stop: the length exactly at its end, T 75)
          *m->links[m->linkIndex(a.link)].layout.reel_length.of(state.data()) = a.hold_length;
        f.energy_change += detail::applyModelChangeJump(*m, *next, t_, state.data());
      }
      changes_.push_back({t_, a});
      m = std::move(next);
    }
    model_ = std::move(m);
    ws_ = Workspace(*model_, ws_.loadFunction(), ws_.controlFunction());
    data_.model = model_.get();
    if (model_->stateSize() != n0) {  // (the old integrator's counts kept, then a new one)
      stepper_->stats(result_);
      newState(state);
      newStepper(stepper_->implicit());
    } else {
      std::copy(state.data(), state.data() + n0, N_VGetArrayPointer(y_));
      if (data_.newton) data_.newton = std::make_unique<detail::NewtonMatrix>(*model_);
    }
    double* y = N_VGetArrayPointer(y_);
    const bool separated = std::any_of(f.actions.begin(), f.actions.end(),
                                       [](const EventAction& a) { return a.separates(); });
    if (separated) f.parts = detail::partOrbits(*model_, t_, y);
    if (monitor_) {
      const StiffnessProgress seen = monitor_->progress();
      monitor_ = std::make_unique<detail::StiffnessMonitor>(*model_);
      monitor_->restore(seen);
    }
    if (events_) events_->changeModel(*model_, t_, y);
    if (cb_.model_changed)
      cb_.model_changed(
          {t_, model_.get(), f.energy_change, f.angular_momentum_change, before.data(), y});
    segmentsFrom(t_);
    return true;
  }

  // A latching reel stuck by the change just made where it cannot stay stuck (theory.md 5.6: a
  // reel whose motion reverses) slips at once: its slip, after `fired`'s, and the change. False
  // (with the error) if the run must stop.
  bool slipsAtOnce(std::vector<FiredEvent>& fired) {
    for (int i = 0; events_ && i < 4; ++i) {
      std::vector<FiredEvent> slips = events_->slipsAt(t_, N_VGetArrayPointer(y_));
      if (slips.empty()) return true;
      fired.push_back(std::move(slips.front()));
      if (!changeModel(fired.back())) return false;
    }
    result_.error = "at t = " + std::to_string(t_) +
                    " s a reel sticks and slips again and again without moving (docs/theory.md "
                    "5.6)";
    return false;
  }

  // The state at t within the last step, from its dense output (into yout_).
  detail::DenseState denseState() {
    return [this](double t, const double*& y) {
      if (stepper_->dky(t, yout_) < 0) return false;
      y = N_VGetArrayPointer(yout_);
      return true;
    };
  }

  // Records the events fired (a continuation's at or before the saved run's end were that
  // run's: their changes are made again, not recorded); a `stop` among them ends the run there.
  // False if it did.
  bool take(const std::vector<FiredEvent>& fired) {
    for (const FiredEvent& f : fired) {
      if (f.time <= result_.continued_from) continue;
      result_.events.push_back(f);
      if (f.stopped) {
        result_.stopped_by_event = f.name;
        keep_going_ = false;
        return false;
      }
    }
    return true;
  }

  // Where the lowest part's centre of mass is at (t, y) (outputs/place.hpp), and its root: the
  // whole system's until an event separates it (theory.md 7.4). Overwrites ws_.
  struct LowestPart {
    Geodetic place;
    int root = 0;
  };
  LowestPart lowestPart(double t, const double* y) {
    computePositions(*model_, ws_, t, y);
    computeVelocities(*model_, ws_, y);
    LowestPart lowest;
    for (int k = 0; k < model_->numLinks(); k = model_->partEnd(k)) {
      const Geodetic place = detail::placeOf(*model_, t, partInvariants(*model_, ws_, k).r_cm);
      if (k == 0 || place.altitude < lowest.place.altitude) lowest = {place, k};
    }
    return lowest;
  }

  // Whether a part's centre of mass (the whole's, in one part) fell below the reentry altitude
  // in the last step: then the crossing is located by bisection on the dense output (to 1e-9 s and
  // rounding), the outputs up to it and one at it written, and the run ends there. Checked a
  // hundred times an orbit, and after every step once within kReentryMargin of the altitude.
  bool reentered() {
    constexpr double kReentryMargin = 50e3;  // [m]
    const double h_end = sim_.reentry_altitude;
    if (!(h_end > 0.0) || t_ < next_reentry_check_) return false;
    const double h = lowestPart(t_, N_VGetArrayPointer(y_)).place.altitude;
    next_reentry_check_ = h > h_end + kReentryMargin ? t_ + 0.01 * model_->orbit.period() : t_;
    if (h > h_end) return false;
    // (above at the step's start: the margin)
    const double hi = detail::bisectCrossing(
        t_ - stepper_->lastStep(), t_,
        [&](double t, const double* y) { return lowestPart(t, y).place.altitude <= h_end; },
        denseState());
    if (hi > sim_.duration) return false;  // (the next run's)
    if (!outputsUpTo(hi, true)) return true;
    if (stepper_->dky(hi, yout_) < 0) {
      result_.error = "dense output failed at the reentry, t = " + std::to_string(hi) + " s";
      return true;
    }
    const double* y = N_VGetArrayPointer(yout_);
    if (keep_going_) output(hi, y);
    const LowestPart lowest = lowestPart(hi, y);
    const Geodetic& place = lowest.place;
    result_.reentered = true;
    if (model_->partEnd(0) < model_->numLinks())  // (in parts)
      result_.reentry_part = model_->links[lowest.root].name;
    result_.reentry_time = hi;
    result_.reentry_latitude = place.latitude;
    result_.reentry_longitude = place.longitude;
    result_.reentry_altitude = place.altitude;
    keep_going_ = false;
    return true;
  }

  // A tether whose roll in its chart passed kChartRollLimit moves to the chart of its present
  // frame (theory.md 3.6: the same material points, positions and velocities); the integrator
  // restarts from the new state with its step.
  bool switchCharts() {
    double* y = N_VGetArrayPointer(y_);
    bool any = false;
    for (const LinkModel& lm : model_->links) {
      if (lm.kind != LinkKind::kTether || !detail::chartNearSingularity(lm, y)) continue;
      detail::switchTetherChart(lm, y);
      ++result_.chart_switches;
      any = true;
    }
    return !any || restartStepper(true, " after a tether's change of chart");
  }

  // `auto` (theory.md 14.5): from the step at which the explicit steps are found held by the
  // stability bound of the chain's fastest elastic mode, the implicit method takes over at the
  // present state.
  bool switchIfStiff() {
    if (!monitor_ || result_.implicit_from >= 0.0) return true;
    const bool stiff = monitor_->stiff(stepper_->lastStep(), ws_, t_, N_VGetArrayPointer(y_));
    result_.fastest_elastic_frequency = monitor_->fastestFrequency();
    if (!stiff) return true;
    result_.implicit_reason = "stiffness (T 62)";
    return switchToImplicit();
  }

  // `auto` after a failed explicit step (theory.md 14.5): the implicit method goes on from the
  // state the failed step started from (ARKODE may have moved y_ on to a state whose derivative
  // it then failed to evaluate), unless the failure is one it cannot mend: tolerances beyond
  // double precision, or a control law's command that is not finite.
  bool fallBackToImplicit(int flag) const {
    return flag != ARK_TOO_MUCH_ACC && ws_.data().bad_command_link < 0;
  }

  // The implicit method from the present state, keeping the run's statistics so far.
  bool switchToImplicit() {
    stepper_->stats(result_);
    try {
      stepper_ = std::make_unique<detail::ImplicitStepper>(ctx_, y_, &data_, sim_, t_);
    } catch (const detail::SundialsError& e) {
      result_.error = std::string("switching to the implicit method failed: ") + e.what();
      return false;
    }
    result_.implicit_from = t_;
    const int stop = enterSegment();
    if (stop < 0) {
      result_.error = "switching to the implicit method failed at t = " + std::to_string(t_) +
                      " s (ARKODE flag " + std::to_string(stop) + ")";
      return false;
    }
    return true;
  }

  // A reference orbit (a free first link's, a separated part's) re-based on its part's centre
  // of mass's osculating orbit once the centre of mass is rebase_distance from it (theory.md
  // 11.6, 7.4), checked a hundred times an orbit; the integrator restarts from the re-based
  // state.
  bool rebaseIfDeviated() {
    if (!(model_->reference.present() || !model_->separated_roots.empty()) ||
        !(sim_.rebase_distance > 0.0))
      return true;
    if (t_ < next_rebase_check_) return true;
    next_rebase_check_ = t_ + 0.01 * model_->orbit.period();
    double* y = N_VGetArrayPointer(y_);
    bool rebased = false;
    auto rebaseIfFar = [&](int root) {
      if (detail::referenceDeviation(*model_, ws_, t_, y, root) <= sim_.rebase_distance) return;
      rebaseReferenceOrbit(*model_, ws_, t_, y, root);
      ++result_.rebases;
      rebased = true;
    };
    rebaseIfFar(0);
    for (int root : model_->separated_roots) rebaseIfFar(root);
    return !rebased || restartStepper(true, " after re-basing the reference orbit");
  }

  // Outputs up to the end of this step from the dense output; an output exactly at a
  // breakpoint is written after the restart (after any velocity jump there).
  bool outputsUpTo(bool at_breakpoint) { return outputsUpTo(t_, at_breakpoint); }
  // The same up to t (within the last step): before t only if `before`.
  bool outputsUpTo(double t, bool before) {
    const double dt_out = sim_.output_interval, t_end = sim_.duration;
    while (keep_going_ &&
           (before ? k_out_ * dt_out < t * (1.0 - 1e-14) : k_out_ * dt_out <= t * (1.0 + 1e-14))) {
      const double to = std::min(k_out_ * dt_out, t_end);
      const int flag = stepper_->dky(std::min(to, t), yout_);
      if (flag < 0) {
        result_.error = "dense output failed at t = " + std::to_string(to) + " s (ARKODE flag " +
                        std::to_string(flag) + ")";
        return false;
      }
      if (!output(to, N_VGetArrayPointer(yout_))) keep_going_ = false;
      ++k_out_;
    }
    return true;
  }

  // A prescribed profile has a derivative jump here: apply the reel's velocity jump and
  // restart the integrator for the next segment.
  bool restart() {
    ++next_stop_;
    detail::applyRateJumps(*model_, ws_, t_, N_VGetArrayPointer(y_));
    detail::sampleReelLaws(*model_, ws_, t_, N_VGetArrayPointer(y_));       // (T 78b)
    if (detail::sampleThrusters(*model_, ws_, t_, N_VGetArrayPointer(y_)))  // (T 80a)
      addPulseStops();
    return restartStepper(false, "");
  }

  // The integrator restarted at (t_, y_) for the present segment: keep_step from the last
  // step's size (the state changed in meaning only), else from a new estimate (a jump).
  bool restartStepper(bool keep_step, const char* after) {
    stepper_->stats(result_);
    const int reset = stepper_->reset(t_, y_, keep_step);
    const int stop = reset < 0 ? reset : enterSegment();
    if (stop < 0) {
      result_.error = std::string("integrator restart") + after +
                      " failed at t = " + std::to_string(t_) + " s (ARKODE flag " +
                      std::to_string(stop) + ")";
      return false;
    }
    return true;
  }

  std::shared_ptr<const Model> model_;  // the run's, as its events changed it (theory.md 7.3)
  const SimulationSpec& sim_;
  const SimulationCallbacks& cb_;
  Workspace ws_;
  detail::RhsData data_;
  OwnedVector y_owner_, yout_owner_;
  N_Vector y_ = nullptr, yout_ = nullptr;  // (the owners')
  SUNContext ctx_;
  std::unique_ptr<detail::Stepper> stepper_;
  std::unique_ptr<detail::StiffnessMonitor> monitor_;  // `auto` only
  std::unique_ptr<detail::EventMonitor> events_;       // with events only
  std::vector<double> stops_;  // the model's breakpoints after the run's start
  size_t next_stop_ = 0;
  bool end_is_breakpoint_ = false;                // a profile's breakpoint at t = duration
  std::optional<RunCheckpoint> last_step_start_;  // before the last step that may reach the end
  const RunCheckpoint* from_ = nullptr;           // a continuation's (the caller's, for the run)
  long k_out_ = 1;  // the next output is k_out_ * output_interval (t = 0 is output 0)
  double next_rebase_check_ = 0.0;   // [s]
  double next_reentry_check_ = 0.0;  // [s]
  double t_ = 0.0;
  long steps_taken_ = 0;            // accepted steps, against sim_.max_steps
  std::vector<double> step_start_;  // `auto` while explicit: the state at t_step_start_
  double t_step_start_ = 0.0;       // [s]
  bool keep_going_ = true;
  bool changed_ = false;                // the last step ended at an event's change of the model
  std::vector<AppliedAction> changes_;  // the model's changes so far (a continuation's too)
  SimulationResult result_;
};

}  // namespace

namespace {

// Why `from` cannot continue a run of this model with these settings (empty: it can).
std::string checkpointProblem(const Model& model, const SimulationSpec& sim,
                              const RunCheckpoint& c) {
  long n = 0;  // (the model as the saved run's changes left it: a release adds states, 7.4)
  try {
    n = detail::replayChanges(model, c.changes).stateSize();
  } catch (const SpecError& e) {
    return std::string("the saved run's changes of the model do not apply to it: ") + e.what();
  }
  if (c.y.size() != n || c.y_step.size() != n)
    return "the saved state has " + std::to_string(c.y.size()) + " entries, the model " +
           std::to_string(n);
  if (!c.y.allFinite() || !c.y_step.allFinite() || !std::isfinite(c.t) ||
      !std::isfinite(c.t_step) || !(c.h_step >= 0.0) || !std::isfinite(c.h_step) ||
      !(c.step_error >= 0.0) || !std::isfinite(c.step_error) || !(c.t_step <= c.t) ||
      !(c.t_step >= 0.0) || c.next_output < 0 || c.steps_taken < 0)
    return "the saved run's times, state or step are not a run's";
  if (!(sim.duration > c.t))
    return "the saved run ends at t = " + std::to_string(c.t) +
           " s: the duration (counted from t = 0) must be after it";
  if (c.implicit && sim.method == IntegratorMethod::kExplicit)
    return "the saved run went on with the implicit method; this one is explicit";
  if (!c.implicit && sim.method == IntegratorMethod::kImplicit)
    return "the saved run is explicit; this one is implicit";
  if (c.stiffness.steps.size() > static_cast<size_t>(detail::StiffnessMonitor::kWindow) ||
      c.stiffness.count < static_cast<long>(c.stiffness.steps.size()))
    return "the saved run's stiffness record is not one";
  return {};
}

SimulationResult runFrom(const Model& model, const SimulationSpec& sim, const VecX& y0,
                         const RunCheckpoint* from, const SimulationCallbacks& cb,
                         const LoadFunction& loads, const ControlFunction& control) {
  const auto wall0 = std::chrono::steady_clock::now();
  SimulationResult result;
  SUNContext ctx = nullptr;
  try {
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    detail::validateEvents(model, sim.events);
    detail::validateBeadTethers(model, sim);
    Run run(model, sim, cb, loads, control, ctx, y0, from);
    result = run.run();
  } catch (const detail::SundialsError& e) {
    result.ok = false;
    result.error = std::string("integrator set-up failed: ") + e.what();
  } catch (const SpecError& e) {  // (events the model cannot have: validateEvents)
    result.ok = false;
    result.error = std::string(e.what());
  } catch (const std::invalid_argument& e) {  // (a checkpoint's events that are not these)
    result.ok = false;
    result.error = std::string("the saved run cannot be continued: ") + e.what();
  }
  if (ctx) SUNContext_Free(&ctx);
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace

SimulationResult simulate(const Model& model, const SimulationSpec& sim, const VecX& y0,
                          const SimulationCallbacks& cb, const LoadFunction& loads,
                          const ControlFunction& control) {
  if (!(sim.start_time >= 0.0 && sim.start_time < sim.duration)) {
    SimulationResult r;
    r.ok = false;
    r.error = "the start time " + std::to_string(sim.start_time) +
              " s must be at least 0 and before the end time " + std::to_string(sim.duration) +
              " s (counted from t = 0)";
    return r;
  }
  if (y0.size() != model.stateSize()) {
    SimulationResult r;
    r.ok = false;
    r.error = "the initial state has " + std::to_string(y0.size()) + " entries, the model " +
              std::to_string(model.stateSize());
    return r;
  }
  return runFrom(model, sim, y0, nullptr, cb, loads, control);
}

SimulationResult simulate(const Model& model, const SimulationSpec& sim, const RunCheckpoint& from,
                          const SimulationCallbacks& cb, const LoadFunction& loads,
                          const ControlFunction& control) {
  const std::string problem = checkpointProblem(model, sim, from);
  if (!problem.empty()) {
    SimulationResult r;
    r.ok = false;
    r.error = "the saved run cannot be continued: " + problem;
    return r;
  }
  return runFrom(model, sim, from.y_step, &from, cb, loads, control);
}

}  // namespace tethys
