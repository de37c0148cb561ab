#include "integrate/steppers.hpp"

#include "chain/workspace.hpp"

#include <algorithm>
#include <cmath>

namespace tethys::detail {

namespace {

// The derivative at (t, y) with the profiles' side of the current segment (RhsData::segment_end).
bool evaluate(RhsData& d, double t, const double* y, double* ydot) {
  if (d.newton) {
    d.last_t = t;
    std::copy(y, y + d.last_y.size(), d.last_y.data());
  }
  const ProfileSide side = t >= d.segment_end - breakpointTolerance(d.segment_end)
                               ? ProfileSide::kBefore
                               : ProfileSide::kAfter;
  return evaluateDerivative(*d.model, *d.ws, t, y, ydot, side);
}

}  // namespace

int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto& d = *static_cast<RhsData*>(user);
  double* f = N_VGetArrayPointer(ydot);
  if (evaluate(d, t, N_VGetArrayPointer(y), f)) return 0;
  const int n = static_cast<int>(N_VGetLength(ydot));
  d.nonfinite_entry =
      static_cast<int>(std::find_if(f, f + n, [](double x) { return !std::isfinite(x); }) - f);
  d.nonfinite_t = t;
  d.nonfinite_link = -1;  // where it came from: the first link whose own terms were not finite
  const auto& links = d.ws->data().links;
  for (int k = 0; k < static_cast<int>(links.size()) && d.nonfinite_link < 0; ++k)
    if (!links[k].h.allFinite() || !links[k].M.allFinite()) d.nonfinite_link = k;
  return 1;  // recoverable: the integrator retries with a smaller step
}

int largestWeightedEntry(N_Vector error, N_Vector weight) {
  const double *e = N_VGetArrayPointer(error), *w = N_VGetArrayPointer(weight);
  int best = -1;
  double largest = 0.0;
  for (int i = 0; i < static_cast<int>(N_VGetLength(error)); ++i)
    if (std::abs(e[i] * w[i]) > largest) {
      largest = std::abs(e[i] * w[i]);
      best = i;
    }
  return best;
}

int newtonSetup(realtype t, N_Vector y, N_Vector, booleantype jok, booleantype* jcur,
                realtype gamma, void* user) {
  auto* d = static_cast<RhsData*>(user);
  if (!jok) {  // the derivative's terms at (t, y), then the elastic Jacobians there
    const double* yv = N_VGetArrayPointer(y);
    const bool evaluated_here =
        t == d->last_t && std::equal(yv, yv + d->last_y.size(), d->last_y.data());
    if (!evaluated_here) {
      ++d->setup_evaluations;
      if (!evaluate(*d, t, yv, d->scratch.data())) return 1;
    }
    d->newton->capture(*d->ws);
  }
  *jcur = jok ? SUNFALSE : SUNTRUE;
  const bool ok = d->newton->factor(gamma);
  return ok ? 0 : 1;  // not definite: recoverable (a smaller step)
}

int newtonSolve(realtype, N_Vector y, N_Vector, N_Vector r, N_Vector z, realtype gamma, realtype,
                int, void* user) {
  auto* d = static_cast<RhsData*>(user);
  // (ARKODE passes the gamma of the present stage; P was factored with the set-up's, which is
  // the same for every stage of a DIRK whose diagonal is constant.)
  if (gamma != d->newton->gamma() && !d->newton->factor(gamma)) return 1;
  d->newton->solve(N_VGetArrayPointer(y), N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}

namespace {

// A linear solver that applies the preconditioner alone: x = P^-1 b, P the chain's Newton
// matrix. With it ARKODE's Newton iteration is a modified Newton iteration in P (theory.md 14.3).
struct NewtonMatrixSolverContent {
  void* data = nullptr;
  SUNPSetupFn setup = nullptr;
  SUNPSolveFn solve = nullptr;
  int last_flag = 0;
};
NewtonMatrixSolverContent& content(SUNLinearSolver S) {
  return *static_cast<NewtonMatrixSolverContent*>(S->content);
}

}  // namespace

SUNLinearSolver newtonMatrixSolver(SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->content = new NewtonMatrixSolverContent;
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->setatimes = [](SUNLinearSolver, void*, SUNATimesFn) { return 0; };  // not needed
  S->ops->setpreconditioner = [](SUNLinearSolver S, void* data, SUNPSetupFn setup,
                                 SUNPSolveFn solve) {
    content(S) = {data, setup, solve, 0};
    return 0;
  };
  S->ops->initialize = [](SUNLinearSolver) { return 0; };
  S->ops->setup = [](SUNLinearSolver S, SUNMatrix) {
    NewtonMatrixSolverContent& c = content(S);
    const int flag = c.setup ? c.setup(c.data) : 0;
    c.last_flag = flag;
    return flag == 0 ? 0 : flag < 0 ? SUNLS_PSET_FAIL_UNREC : SUNLS_PSET_FAIL_REC;
  };
  S->ops->solve = [](SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype tol) {
    NewtonMatrixSolverContent& c = content(S);
    const int flag = c.solve(c.data, b, x, tol, SUN_PREC_LEFT);
    c.last_flag = flag;
    return flag == 0 ? 0 : flag < 0 ? SUNLS_PSOLVE_FAIL_UNREC : SUNLS_PSOLVE_FAIL_REC;
  };
  S->ops->numiters = [](SUNLinearSolver) { return 1; };
  S->ops->resnorm = [](SUNLinearSolver) { return realtype(0); };
  S->ops->lastflag = [](SUNLinearSolver S) { return sunindextype(content(S).last_flag); };
  S->ops->free = [](SUNLinearSolver S) {
    delete static_cast<NewtonMatrixSolverContent*>(S->content);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return 0;
  };
  return S;
}

int errorWeights(N_Vector y, N_Vector ewt, void* user) {
  const auto* d = static_cast<const RhsData*>(user);
  const int n_all = static_cast<int>(N_VGetLength(y)), n = d->model->constantBlocksStart();
  const double scale = std::sqrt(static_cast<double>(n_all) / n);
  const double* yv = N_VGetArrayPointer(y);
  double* w = N_VGetArrayPointer(ewt);
  for (int i = 0; i < n_all; ++i) {
    const bool block = i >= n;  // (the blocks are the state's last)
    w[i] = block ? 0.0 : scale / (d->rtol * std::abs(yv[i]) + d->atol);
  }
  return 0;
}

int piStepSize(N_Vector, realtype, realtype h1, realtype, realtype, realtype e1, realtype, realtype,
               int, int p, realtype* hnew, void* controller) {
  // T 70: ARKODE's default gains for ERKStep, (k1, k2) = (0.8, 0.31) over the embedded method's
  // order p, and its floor of 1e-10 on the error norms; ARKODE then applies its safety factor
  // and growth bounds to *hnew.
  constexpr double kK1 = 0.8, kK2 = 0.31, kTiny = 1e-10;
  auto& c = *static_cast<StepController*>(controller);
  c.last = e1;
  const double k = p;
  *hnew =
      h1 * std::pow(std::max(e1, kTiny), -kK1 / k) * std::pow(std::max(c.error, kTiny), kK2 / k);
  return 0;
}

// ARKODE's own messages are not printed: every failure is reported through its flag.
void silentErrors(int, const char*, const char*, char*, void*) {}

}  // namespace tethys::detail
