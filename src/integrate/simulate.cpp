#include "tethys/simulate.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "../mechanics/links.hpp"
#include "events.hpp"

namespace tethys {

namespace {

// |roll| of a tether frame beyond which the run stops: its pitch-roll angles are singular at
// 90 deg (the tether along the orbit normal of P).
constexpr double kTetherRollLimit = 85.0 * kDegToRad;

struct RhsData {
  const Model* model;
  Workspace* ws;
  /// End of the current integration segment [s]: the step that lands on a breakpoint must not
  /// see the jump there, so from segment_end on the profiles are limits from before it.
  double segment_end = 0.0;
};

int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<RhsData*>(user);
  const ProfileSide side = t >= d->segment_end - breakpointTolerance(d->segment_end)
                               ? ProfileSide::kBefore
                               : ProfileSide::kAfter;
  const bool finite = evaluateDerivative(*d->model, *d->ws, t, N_VGetArrayPointer(y),
                                         N_VGetArrayPointer(ydot), side);
  return finite ? 0 : 1;  // recoverable: the integrator retries with a smaller step
}

void silentErrors(int, const char*, const char*, char*, void*) {}

// One interface over ERKStep and ARKStep.
class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual int evolve(double tout, N_Vector y, double* t) = 0;
  virtual int dky(double t, N_Vector out) = 0;
  virtual int reset(double t, N_Vector y) = 0;
  virtual int stopTime(double t) = 0;
  virtual void stats(SimulationResult& r) = 0;
};

class ExplicitStepper : public Stepper {
 public:
  ExplicitStepper(SUNContext ctx, N_Vector y, RhsData* data, const SimulationSpec& s) {
    mem_ = ERKStepCreate(rhs, 0.0, y, ctx);
    ERKStepSetUserData(mem_, data);
    ERKStepSStolerances(mem_, s.rtol, s.atol);
    ERKStepSetTableNum(mem_, s.method == IntegratorMethod::kExplicitHigh
                                 ? ARKODE_FEHLBERG_13_7_8
                                 : ARKODE_DORMAND_PRINCE_7_4_5);
    ERKStepSetMaxNumSteps(mem_, s.max_steps);
    ERKStepSetMaxErrTestFails(mem_, 50);
    ERKStepSetErrHandlerFn(mem_, silentErrors, nullptr);
  }
  ~ExplicitStepper() override { ERKStepFree(&mem_); }
  int evolve(double tout, N_Vector y, double* t) override {
    return ERKStepEvolve(mem_, tout, y, t, ARK_ONE_STEP);
  }
  int dky(double t, N_Vector out) override { return ERKStepGetDky(mem_, t, 0, out); }
  // A full re-initialization: ERKStepReset would reuse the last stage (FSAL) of the step before
  // the breakpoint, computed from the state before a velocity jump.
  int reset(double t, N_Vector y) override { return ERKStepReInit(mem_, rhs, t, y); }
  int stopTime(double t) override { return ERKStepSetStopTime(mem_, t); }
  void stats(SimulationResult& r) override {
    long v = 0;
    ERKStepGetNumSteps(mem_, &v);
    r.steps += v;
    ERKStepGetNumRhsEvals(mem_, &v);
    r.rhs_evaluations += v;
    ERKStepGetNumErrTestFails(mem_, &v);
    r.failed_steps += v;
  }

 private:
  void* mem_ = nullptr;
};

class ImplicitStepper : public Stepper {
 public:
  ImplicitStepper(SUNContext ctx, N_Vector y, RhsData* data, const SimulationSpec& s) {
    mem_ = ARKStepCreate(nullptr, rhs, 0.0, y, ctx);
    ARKStepSetUserData(mem_, data);
    ARKStepSStolerances(mem_, s.rtol, s.atol);
    const sunindextype n = N_VGetLength(y);
    A_ = SUNDenseMatrix(n, n, ctx);
    ls_ = SUNLinSol_Dense(y, A_, ctx);
    ARKStepSetLinearSolver(mem_, ls_, A_);  // Jacobian by internal difference quotients
    ARKStepSetOrder(mem_, 4);
    ARKStepSetMaxNumSteps(mem_, s.max_steps);
    ARKStepSetErrHandlerFn(mem_, silentErrors, nullptr);
  }
  ~ImplicitStepper() override {
    ARKStepFree(&mem_);
    SUNLinSolFree(ls_);
    SUNMatDestroy(A_);
  }
  int evolve(double tout, N_Vector y, double* t) override {
    return ARKStepEvolve(mem_, tout, y, t, ARK_ONE_STEP);
  }
  int dky(double t, N_Vector out) override { return ARKStepGetDky(mem_, t, 0, out); }
  int reset(double t, N_Vector y) override { return ARKStepReInit(mem_, nullptr, rhs, t, y); }
  int stopTime(double t) override { return ARKStepSetStopTime(mem_, t); }
  void stats(SimulationResult& r) override {
    long v = 0, w = 0;
    ARKStepGetNumSteps(mem_, &v);
    r.steps += v;
    ARKStepGetNumRhsEvals(mem_, &w, &v);
    r.rhs_evaluations += v + w;
    ARKStepGetNumErrTestFails(mem_, &v);
    r.failed_steps += v;
  }

 private:
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
};

}  // namespace

std::string stateProblem(const Model& model, double t, const double* y) {
  for (int i = 0; i < model.stateSize(); ++i)
    if (!std::isfinite(y[i])) return "the state is not finite (index " + std::to_string(i) + ")";
  for (const LinkModel& lm : model.links) {
    if (!lm.isTether()) continue;
    const ModalIntegrals& mi = lm.tether.modal();
    if (!lm.tether.tension_only && mi.nf() > 0) {
      // Eq. (18) assumes a taut tether: stop where the strain is not positive somewhere.
      const double l = lm.tether.length(t).value;
      int at = 0;
      const double eps = detail::minProbeStrain(mi, lm.layout.modal.of(y), l, &at);
      if (eps <= 0.0) {
        std::ostringstream s;
        s << "tether '" << lm.name << "' went slack (strain " << eps
          << " at x/l = " << ModalIntegrals::probeXi(at)
          << "): eq. (18) assumes a taut tether; set tension_only: true on it to simulate slack "
             "episodes";
        return s.str();
      }
    }
    const double roll = lm.layout.attitude.of(y)[1];
    const double wrapped = std::remainder(roll, 2.0 * kPi);
    if (std::abs(std::cos(wrapped)) < std::cos(kTetherRollLimit)) {
      std::ostringstream s;
      s << "tether '" << lm.name << "' frame reached roll " << wrapped * kRadToDeg
        << " deg relative to the initial orbit plane: its pitch-roll angles are singular at 90 deg";
      return s.str();
    }
  }
  return {};
}

SimulationResult simulate(const Model& model, const SimulationSpec& sim, const VecX& y0,
                          const SimulationCallbacks& cb, const LoadFunction& loads) {
  const auto wall0 = std::chrono::steady_clock::now();
  SimulationResult result;
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  const int n = model.stateSize();
  N_Vector y = N_VNew_Serial(n, ctx), yout = N_VNew_Serial(n, ctx);
  std::copy(y0.data(), y0.data() + n, N_VGetArrayPointer(y));
  Workspace ws(model, loads);
  RhsData data{&model, &ws};
  {
    std::unique_ptr<Stepper> stepper;
    if (sim.method == IntegratorMethod::kImplicit)
      stepper = std::make_unique<ImplicitStepper>(ctx, y, &data, sim);
    else
      stepper = std::make_unique<ExplicitStepper>(ctx, y, &data, sim);

    const double t_end = sim.duration, dt_out = sim.output_interval;
    std::vector<double> stops;
    for (double b : model.breakpoints())
      if (b > 0.0 && b < t_end) stops.push_back(b);
    stops.push_back(t_end);
    size_t next_stop = 0;
    stepper->stopTime(stops[0]);
    data.segment_end = stops[0];
    long k_out = 0;
    double t = 0.0;
    // Every output goes through here, so the result knows what its outputs cover.
    auto output = [&](double to, const double* state) {
      result.t_last_output = to;
      return !cb.output || cb.output(to, state);
    };
    bool keep_going = output(0.0, N_VGetArrayPointer(y));
    k_out = 1;
    result.error = stateProblem(model, 0.0, N_VGetArrayPointer(y));
    if (!result.error.empty()) keep_going = false;
    while (keep_going && t < t_end) {
      const int flag = stepper->evolve(stops[next_stop], y, &t);
      if (flag < 0) {
        std::ostringstream s;
        s << "integrator failed at t = " << t << " s (ARKODE flag " << flag << ")";
        result.error = s.str();
        break;
      }
      const std::string problem = stateProblem(model, t, N_VGetArrayPointer(y));
      // Outputs up to the end of this step from the dense output; an output exactly at a
      // breakpoint is written after the restart (after any velocity jump there).
      const bool at_stop = flag == ARK_TSTOP_RETURN && next_stop + 1 < stops.size();
      while (keep_going &&
             (at_stop ? k_out * dt_out < t * (1.0 - 1e-14) : k_out * dt_out <= t * (1.0 + 1e-14))) {
        const double to = std::min(k_out * dt_out, t_end);
        stepper->dky(std::min(to, t), yout);
        if (!output(to, N_VGetArrayPointer(yout))) keep_going = false;
        ++k_out;
      }
      if (cb.step && !cb.step(t)) keep_going = false;
      if (!problem.empty()) {
        std::ostringstream s;
        s << "stopped at t = " << t << " s: " << problem;
        result.error = s.str();
        break;
      }
      if (flag == ARK_TSTOP_RETURN && next_stop + 1 < stops.size()) {
        // A prescribed profile has a derivative jump here: restart the integrator.
        ++next_stop;
        detail::applyRateJumps(model, ws, t, N_VGetArrayPointer(y));  // a reel's start or stop
        stepper->stats(result);
        data.segment_end = stops[next_stop];
        stepper->reset(t, y);
        stepper->stopTime(stops[next_stop]);
      }
    }
    // Final output at t_end if the interval does not divide the duration.
    if (result.error.empty() && keep_going && t >= t_end &&
        (k_out - 1) * dt_out < t_end * (1.0 - 1e-14)) {
      output(t_end, N_VGetArrayPointer(y));
    }
    stepper->stats(result);
    result.t_end = t;
    result.stopped_early = result.error.empty() && !keep_going;
  }
  result.ok = result.error.empty();
  N_VDestroy(y);
  N_VDestroy(yout);
  SUNContext_Free(&ctx);
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace tethys
