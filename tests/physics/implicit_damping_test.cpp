// What the implicit method does to a mode it steps over (docs/theory.md 14.4): on a linear mode
// of frequency omega, a Runge-Kutta step of size h multiplies the modal amplitude by the method's
// stability function R(i omega h), R(z) = 1 + z b^T (I - z A)^-1 1 from its Butcher table. The
// test computes R from the table ARKODE loads for the implicit method and checks it against
// ARKStep integrating an undamped oscillator at fixed steps with that table, then checks the
// per-period amplitude and frequency errors that docs/theory.md 14.4 quotes.
#include <arkode/arkode_arkstep.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

namespace {

constexpr double kPi = 3.14159265358979323846;
using Complex = std::complex<double>;

// R(z) of the method's DIRK table.
Complex stabilityFunction(ARKodeButcherTable B, Complex z) {
  const int s = B->stages;
  Eigen::MatrixXcd M = Eigen::MatrixXcd::Identity(s, s);
  Eigen::VectorXcd b(s);
  for (int i = 0; i < s; ++i) {
    b[i] = B->b[i];
    for (int j = 0; j < s; ++j) M(i, j) -= z * B->A[i][j];
  }
  const Eigen::VectorXcd x = M.partialPivLu().solve(Eigen::VectorXcd::Ones(s));
  return 1.0 + z * (b.transpose() * x)(0);
}

struct Oscillator {
  double omega2;
};

int oscillatorRhs(realtype, N_Vector y, N_Vector ydot, void* user) {
  const double w2 = static_cast<Oscillator*>(user)->omega2;
  const double* v = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  d[0] = v[1];
  d[1] = -w2 * v[0];
  return 0;
}

// x(N h) of x'' = -omega^2 x from x = 1, x' = 0 by ARKStep with the table at the fixed step h.
double integrateOscillator(double omega, double h, int steps) {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(2, ctx);
  N_VGetArrayPointer(y)[0] = 1.0;
  N_VGetArrayPointer(y)[1] = 0.0;
  Oscillator data{omega * omega};
  void* mem = ARKStepCreate(nullptr, oscillatorRhs, 0.0, y, ctx);
  SUNMatrix A = SUNDenseMatrix(2, 2, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, A, ctx);
  ARKStepSetUserData(mem, &data);
  ARKStepSetLinearSolver(mem, ls, A);
  ARKStepSetLinear(mem, 0);  // linear: one Newton iteration is the exact stage solution
  ARKStepSetTableNum(mem, ARKODE_ARK437L2SA_DIRK_7_3_4, ARKODE_ERK_NONE);
  ARKStepSStolerances(mem, 1e-13, 1e-13);
  ARKStepSetFixedStep(mem, h);
  ARKStepSetMaxNumSteps(mem, steps + 10);
  double t = 0.0;
  ARKStepSetStopTime(mem, steps * h);
  ARKStepEvolve(mem, steps * h, y, &t, ARK_NORMAL);
  const double x = N_VGetArrayPointer(y)[0];
  ARKStepFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return x;
}

TEST(ImplicitDamping, StabilityFunctionIsWhatTheIntegratorDoes) {
  ARKodeButcherTable B = ARKodeButcherTable_LoadDIRK(ARKODE_ARK437L2SA_DIRK_7_3_4);
  ASSERT_NE(B, nullptr);
  EXPECT_EQ(B->q, 4);  // order 4
  EXPECT_EQ(B->p, 3);  // embedding of order 3
  const double omega = 2.0;
  for (double h_over_T : {0.05, 0.2, 1.0, 3.0}) {
    const double h = h_over_T * 2.0 * kPi / omega;
    const int steps = 40;
    const Complex R = stabilityFunction(B, Complex(0.0, omega * h));
    // From x = 1, x' = 0 the mode is the sum of the two eigencomponents e^(+-i omega t) / 2: after
    // N steps x = Re R(i omega h)^N (R has real coefficients).
    const double predicted = std::pow(R, steps).real();
    EXPECT_NEAR(integrateOscillator(omega, h, steps), predicted, 1e-10) << "h/T " << h_over_T;
  }
  ARKodeButcherTable_Free(B);
}

// The numbers docs/theory.md 14.4 quotes, from R of the table: per period T of a resolved mode
// the amplitude loss 1 - |R(i omega h)|^(T/h) and the relative frequency error
// arg R / (omega h) - 1; per step of a mode stepped over, |R(i omega h)|.
TEST(ImplicitDamping, TheDocumentedErrors) {
  ARKodeButcherTable B = ARKodeButcherTable_LoadDIRK(ARKODE_ARK437L2SA_DIRK_7_3_4);
  ASSERT_NE(B, nullptr);
  struct Resolved {
    double h_over_T, amplitude_loss, frequency_error;
  };
  for (const Resolved& row : {Resolved{0.1, 1.45e-7, -2.59e-5}, Resolved{0.2, 1.11e-5, -3.94e-4},
                              Resolved{0.5, 2.75e-3, -1.12e-2}}) {
    const double wh = 2.0 * kPi * row.h_over_T;
    const Complex R = stabilityFunction(B, Complex(0.0, wh));
    const double loss = 1.0 - std::pow(std::abs(R), 1.0 / row.h_over_T);
    EXPECT_NEAR(loss, row.amplitude_loss, 0.01 * row.amplitude_loss) << "h/T " << row.h_over_T;
    EXPECT_NEAR(std::arg(R) / wh - 1.0, row.frequency_error, 0.01 * std::abs(row.frequency_error))
        << "h/T " << row.h_over_T;
  }
  struct SteppedOver {
    double omega_h, factor;
  };
  for (const SteppedOver& row : {SteppedOver{10.0, 0.933}, SteppedOver{30.0, 0.763},
                                 SteppedOver{100.0, 0.274}, SteppedOver{1000.0, 0.0280}}) {
    EXPECT_NEAR(std::abs(stabilityFunction(B, Complex(0.0, row.omega_h))), row.factor,
                0.002 * row.factor)
        << "omega h " << row.omega_h;
  }
  ARKodeButcherTable_Free(B);
}

}  // namespace
