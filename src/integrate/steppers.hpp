// The ARKODE steppers behind simulate() (private to the library): ERKStep (explicit) and
// ARKStep (implicit, Newton iterations in the chain's Newton matrix) behind one interface. Every
// SUNDIALS call that can fail is checked; a failure while setting up throws SundialsError, which
// simulate() reports.
#pragma once

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "chain/newton_matrix.hpp"

#include "tethys/simulate.hpp"

namespace tethys::detail {

struct SundialsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws SundialsError naming the call unless flag is a success (>= 0).
inline void check(int flag, const char* call) {
  if (flag < 0)
    throw SundialsError(std::string(call) + " failed (flag " + std::to_string(flag) + ")");
}

/// The right-hand side ARKODE calls, and what it needs.
struct RhsData {
  const Model* model = nullptr;
  Workspace* ws = nullptr;
  /// End of the current integration segment [s]: the step that lands on a breakpoint must not
  /// see the jump there, so from segment_end on the profiles are limits from before it.
  double segment_end = 0.0;
  double rtol = 0.0, atol = 0.0;  // the run's tolerances (for errorWeights)
  /// The implicit stepper's Newton matrix, a derivative's scratch, the state of the last
  /// evaluation (a set-up at that state reuses its terms) and the evaluations set-ups made.
  std::unique_ptr<NewtonMatrix> newton;
  VecX scratch, last_y;
  double last_t = 0.0;
  long setup_evaluations = 0;
  /// The first entry of the last derivative that was not finite, its time, and the first link
  /// whose own terms (before the chain's solve) were not finite there (-1: none).
  int nonfinite_entry = -1, nonfinite_link = -1;
  double nonfinite_t = 0.0;
};
int rhs(realtype t, N_Vector y, N_Vector ydot, void* user);
/// ARKODE's preconditioner set-up and solve: the chain's Newton matrix (newton_matrix.hpp).
int newtonSetup(realtype t, N_Vector y, N_Vector fy, booleantype jok, booleantype* jcur,
                realtype gamma, void* user);
int newtonSolve(realtype t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, realtype gamma,
                realtype delta, int lr, void* user);
/// The error weights with constant blocks in the state (a reference orbit's, theory.md 11.6;
/// the tethers' charts, 3.6): none on them (constant between restarts), and on the n physical
/// entries of the N
/// sqrt(N / n) / (rtol |y_i| + atol), so that the WRMS norm over all N is the norm over the
/// physical entries alone: the steps do not depend on the block.
int errorWeights(N_Vector y, N_Vector ewt, void* user);
/// A linear solver that applies the preconditioner alone (x = P^-1 b): ARKODE's Newton
/// iteration becomes a modified Newton iteration in the chain's Newton matrix.
SUNLinearSolver newtonMatrixSolver(SUNContext ctx);

/// The explicit method's step-size controller: ARKODE's default for ERKStep, the PI formula of
/// T 70, with its error history kept here instead of inside ARKODE, where a saved run can restore
/// it (theory.md 7.2). ARKODE passes each attempt's biased error norm; accept() enters the last
/// one into the history after an accepted step, clear() empties it as ARKODE's
/// ERKStepSetInitStep does. (The same steps as ARKODE's own controller, to the bit.)
struct StepController {
  double error = 1.0;  // [-] the last accepted step's (ARKODE's ehist[0])
  double last = 1.0;   // [-] the last attempt's
  void accept() { error = last; }
  void clear() { error = 1.0; }
};
/// ARKAdaptFn of a StepController (user_data): the next step from the attempt's h1 and e1.
int piStepSize(N_Vector y, realtype t, realtype h1, realtype h2, realtype h3, realtype e1,
               realtype e2, realtype e3, int q, int p, realtype* hnew, void* controller);
/// The entry i with the largest |error_i weight_i| (-1 if all are 0).
int largestWeightedEntry(N_Vector error, N_Vector weight);
void silentErrors(int, const char*, const char*, char*, void*);

// One interface over ERKStep and ARKStep.
class Stepper {
 public:
  explicit Stepper(N_Vector y) : error_(N_VClone(y)), weight_(N_VClone(y)) {}
  virtual ~Stepper() {
    N_VDestroy(error_);
    N_VDestroy(weight_);
  }
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;
  virtual int evolve(double tout, N_Vector y, double* t) = 0;
  virtual int dky(double t, N_Vector out) = 0;
  /// Restarts at (t, y); keep_step: from the last step's size (the state changed in meaning
  /// only, theory.md 11.6), else from a new estimate (a jump at a breakpoint).
  virtual int reset(double t, N_Vector y, bool keep_step = false) = 0;
  virtual int stopTime(double t) = 0;
  /// A continuation's first step (theory.md 7.2): of size h (0: ARKODE's estimate), with the
  /// explicit controller's error history; not `first`: the step is not the first since a
  /// (re)start, and its growth is bounded as any later step's.
  virtual int resume(double h, double error, bool first) = 0;
  /// The explicit controller's error history (T 70; 1 for the implicit method), and whether
  /// the next step is the first since the integrator (re)started.
  virtual double stepError() const { return 1.0; }
  bool firstStep() const { return first_step_; }
  virtual bool implicit() const = 0;
  /// [s] The step the next evolve attempts (0: ARKODE's estimate, after a restart without one).
  double nextStep() { return first_step_ ? init_step_ : currentStep(); }
  virtual void stats(SimulationResult& r) = 0;
  /// [s] The size of the last accepted step (0 before the first).
  virtual double lastStep() = 0;
  /// The step it was trying [s], and the state entry with the largest weighted local error
  /// estimate of its last attempt (-1 if it has none), for a failure's message.
  virtual double currentStep() = 0;
  int largestErrorEntry() {
    return localErrors(error_, weight_) ? largestWeightedEntry(error_, weight_) : -1;
  }

 protected:
  /// The last attempt's local error estimates and the error weights.
  virtual bool localErrors(N_Vector error, N_Vector weight) = 0;
  /// ARKODE's bounds on a step's growth over the last, and on the first step's over its
  /// estimate (its defaults, set here: a continuation's first step is bounded as any later one,
  /// and the first steps after its restarts as ever).
  static constexpr double kMaxGrowth = 20.0, kMaxFirstGrowth = 1e4;
  /// ERKStepSetMaxFirstGrowth or ARKStepSetMaxFirstGrowth, on the stepper's memory.
  using FirstGrowthSetter = int (*)(void*, realtype);
  /// The bookkeeping after evolve's flag: the first step taken, and a continuation's first-step
  /// bound put back to ARKODE's.
  int stepTaken(int flag, void* mem, FirstGrowthSetter set) {
    if (flag < 0) return flag;
    first_step_ = false;
    if (!restore_first_growth_) return flag;
    restore_first_growth_ = false;
    const int growth = set(mem, kMaxFirstGrowth);
    return growth < 0 ? growth : flag;
  }
  /// A continuation's first step: h (after set_init_step's flag), bounded as a later step's
  /// unless it is a first step.
  int resumed(int set_init_step, double h, bool first, void* mem, FirstGrowthSetter set) {
    first_step_ = first;
    init_step_ = h;
    restore_first_growth_ = !first;
    return set_init_step < 0 || first ? set_init_step : set(mem, kMaxGrowth);
  }
  /// After a reset with a first step of h (0: ARKODE's estimate).
  void restarted(double h) {
    first_step_ = true;
    init_step_ = h;
  }

 private:
  bool first_step_ = true;
  double init_step_ = 0.0;             // [s] the first step's, given (0: ARKODE's estimate)
  bool restore_first_growth_ = false;  // a continuation's first step is under way

 private:
  N_Vector error_, weight_;  // (a failure's message)
};

class ExplicitStepper : public Stepper {
 public:
  /// From (t0, y).
  ExplicitStepper(SUNContext ctx, N_Vector y, RhsData* data, const SimulationSpec& s,
                  double t0 = 0.0)
      : Stepper(y) {
    mem_ = ERKStepCreate(rhs, t0, y, ctx);
    if (!mem_) throw SundialsError("ERKStepCreate failed (out of memory)");
    check(ERKStepSetUserData(mem_, data), "ERKStepSetUserData");
    if (data->model->constantBlocksStart() < data->model->stateSize())
      check(ERKStepWFtolerances(mem_, errorWeights), "ERKStepWFtolerances");
    else
      check(ERKStepSStolerances(mem_, s.rtol, s.atol), "ERKStepSStolerances");
    check(ERKStepSetTableNum(mem_, s.method == IntegratorMethod::kExplicitHigh
                                       ? ARKODE_FEHLBERG_13_7_8
                                       : ARKODE_DORMAND_PRINCE_7_4_5),
          "ERKStepSetTableNum");
    check(ERKStepSetMaxNumSteps(mem_, s.max_steps), "ERKStepSetMaxNumSteps");
    check(ERKStepSetMaxErrTestFails(mem_, 50), "ERKStepSetMaxErrTestFails");
    check(ERKStepSetErrHandlerFn(mem_, silentErrors, nullptr), "ERKStepSetErrHandlerFn");
    check(ERKStepSetAdaptivityFn(mem_, piStepSize, &controller_), "ERKStepSetAdaptivityFn");
    check(ERKStepSetMaxGrowth(mem_, kMaxGrowth), "ERKStepSetMaxGrowth");
    check(ERKStepSetMaxFirstGrowth(mem_, kMaxFirstGrowth), "ERKStepSetMaxFirstGrowth");
  }
  ~ExplicitStepper() override { ERKStepFree(&mem_); }
  double currentStep() override {
    double h = 0.0;
    return ERKStepGetCurrentStep(mem_, &h) < 0 ? 0.0 : h;
  }
  bool localErrors(N_Vector error, N_Vector weight) override {
    return ERKStepGetEstLocalErrors(mem_, error) >= 0 && ERKStepGetErrWeights(mem_, weight) >= 0;
  }
  int evolve(double tout, N_Vector y, double* t) override {
    const int flag = ERKStepEvolve(mem_, tout, y, t, ARK_ONE_STEP);
    if (flag >= 0) controller_.accept();  // (one step per call)
    return stepTaken(flag, mem_, ERKStepSetMaxFirstGrowth);
  }
  int dky(double t, N_Vector out) override { return ERKStepGetDky(mem_, t, 0, out); }
  // A full re-initialization: ERKStepReset would reuse the last stage (FSAL) of the step before
  // the breakpoint, computed from the state before a velocity jump.
  int reset(double t, N_Vector y, bool keep_step) override {
    double h = 0.0;
    if (keep_step && ERKStepGetLastStep(mem_, &h) < 0) h = 0.0;
    const int flag = ERKStepSetInitStep(mem_, h);  // (which clears ARKODE's error history)
    controller_.clear();
    restarted(h);
    return flag < 0 ? flag : ERKStepReInit(mem_, rhs, t, y);
  }
  int stopTime(double t) override { return ERKStepSetStopTime(mem_, t); }
  int resume(double h, double error, bool first) override {
    controller_.error = error;
    return resumed(ERKStepSetInitStep(mem_, h), h, first, mem_, ERKStepSetMaxFirstGrowth);
  }
  double stepError() const override { return controller_.error; }
  bool implicit() const override { return false; }
  double lastStep() override {
    double h = 0.0;
    return ERKStepGetLastStep(mem_, &h) < 0 ? 0.0 : h;
  }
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
  StepController controller_;
};

class ImplicitStepper : public Stepper {
 public:
  /// From (t0, y).
  ImplicitStepper(SUNContext ctx, N_Vector y, RhsData* data, const SimulationSpec& s,
                  double t0 = 0.0)
      : Stepper(y), data_(data) {
    mem_ = ARKStepCreate(nullptr, rhs, t0, y, ctx);
    if (!mem_) throw SundialsError("ARKStepCreate failed (out of memory)");
    check(ARKStepSetUserData(mem_, data), "ARKStepSetUserData");
    if (data->model->constantBlocksStart() < data->model->stateSize())
      check(ARKStepWFtolerances(mem_, errorWeights), "ARKStepWFtolerances");
    else
      check(ARKStepSStolerances(mem_, s.rtol, s.atol), "ARKStepSStolerances");
    // The Newton iteration's linear solves by the chain's Newton matrix (theory.md 14): a
    // modified Newton iteration in P, built afresh at the start of every step.
    data->newton = std::make_unique<NewtonMatrix>(*data->model);
    data->scratch = VecX::Zero(N_VGetLength(y));
    data->last_y = VecX::Zero(N_VGetLength(y));
    ls_ = newtonMatrixSolver(ctx);
    if (!ls_) throw SundialsError("the Newton matrix's linear solver could not be created");
    check(ARKStepSetLinearSolver(mem_, ls_, nullptr), "ARKStepSetLinearSolver");
    check(ARKStepSetPreconditioner(mem_, newtonSetup, newtonSolve), "ARKStepSetPreconditioner");
    check(ARKStepSetLSetupFrequency(mem_, 1), "ARKStepSetLSetupFrequency");
    check(ARKStepSetJacEvalFrequency(mem_, 1), "ARKStepSetJacEvalFrequency");
    // ARK4(3)7L[2]SA's DIRK (Kennedy and Carpenter 2019): order 4, L-stable, stiffly accurate,
    // an explicit first stage (theory.md 14.4 for the choice).
    check(ARKStepSetTableNum(mem_, ARKODE_ARK437L2SA_DIRK_7_3_4, ARKODE_ERK_NONE),
          "ARKStepSetTableNum");
    check(ARKStepSetPredictorMethod(mem_, 1), "ARKStepSetPredictorMethod");  // dense output
    check(ARKStepSetDeduceImplicitRhs(mem_, SUNTRUE), "ARKStepSetDeduceImplicitRhs");
    check(ARKStepSetMaxNumSteps(mem_, s.max_steps), "ARKStepSetMaxNumSteps");
    check(ARKStepSetErrHandlerFn(mem_, silentErrors, nullptr), "ARKStepSetErrHandlerFn");
    check(ARKStepSetMaxGrowth(mem_, kMaxGrowth), "ARKStepSetMaxGrowth");
    check(ARKStepSetMaxFirstGrowth(mem_, kMaxFirstGrowth), "ARKStepSetMaxFirstGrowth");
  }
  ~ImplicitStepper() override {
    ARKStepFree(&mem_);
    SUNLinSolFree(ls_);
  }
  double currentStep() override {
    double h = 0.0;
    return ARKStepGetCurrentStep(mem_, &h) < 0 ? 0.0 : h;
  }
  bool localErrors(N_Vector error, N_Vector weight) override {
    return ARKStepGetEstLocalErrors(mem_, error) >= 0 && ARKStepGetErrWeights(mem_, weight) >= 0;
  }
  int evolve(double tout, N_Vector y, double* t) override {
    return stepTaken(ARKStepEvolve(mem_, tout, y, t, ARK_ONE_STEP), mem_, ARKStepSetMaxFirstGrowth);
  }
  int dky(double t, N_Vector out) override { return ARKStepGetDky(mem_, t, 0, out); }
  int reset(double t, N_Vector y, bool keep_step) override {
    double h = 0.0;
    if (keep_step && ARKStepGetLastStep(mem_, &h) < 0) h = 0.0;
    const int flag = ARKStepSetInitStep(mem_, h);
    data_->last_t = std::numeric_limits<double>::quiet_NaN();  // the state may have jumped
    restarted(h);
    return flag < 0 ? flag : ARKStepReInit(mem_, nullptr, rhs, t, y);
  }
  int stopTime(double t) override { return ARKStepSetStopTime(mem_, t); }
  // (The implicit method's predictor reads the last step's interpolant, which a continuation
  // does not have: its steps equal the unsplit run's to the tolerances, not to the bit.)
  int resume(double h, double, bool first) override {
    return resumed(ARKStepSetInitStep(mem_, h), h, first, mem_, ARKStepSetMaxFirstGrowth);
  }
  bool implicit() const override { return true; }
  double lastStep() override {
    double h = 0.0;
    return ARKStepGetLastStep(mem_, &h) < 0 ? 0.0 : h;
  }
  void stats(SimulationResult& r) override {
    long v = 0, w = 0;
    ARKStepGetNumSteps(mem_, &v);
    r.steps += v;
    ARKStepGetNumRhsEvals(mem_, &w, &v);
    r.rhs_evaluations += v + w;
    ARKStepGetNumErrTestFails(mem_, &v);
    r.failed_steps += v;
    r.rhs_evaluations += data_->setup_evaluations;
    data_->setup_evaluations = 0;
    ARKStepGetNumNonlinSolvIters(mem_, &v);
    r.newton_iterations += v;
    ARKStepGetNumLinSolvSetups(mem_, &v);
    r.newton_setups += v;
  }

 private:
  void* mem_ = nullptr;
  RhsData* data_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
};

}  // namespace tethys::detail
