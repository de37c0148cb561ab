// The longitudinal shapes (odd Legendre polynomials, docs/theory.md 2.2) up to the limit of 10
// modes per direction: orthogonal, the link mass matrix well-conditioned, and the frequencies of
// the linearized engine converging to closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/paper_systems.hpp"
#include "../support/spectra.hpp"
#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/limits.hpp"
#include "tethys/outputs.hpp"

namespace tethys {
namespace {

TEST(ModalIntegrals, ShapesAreOrthogonalWithUnitTips) {
  const ModalIntegrals mi = computeModalIntegrals(10, 10, 10);
  for (int j = 0; j < 10; ++j) {
    EXPECT_NEAR(shapeU(j, 0.0), 0.0, 1e-15);
    EXPECT_NEAR(shapeU(j, 1.0), 1.0, 1e-13);
    for (int k = 0; k < 10; ++k) {
      // int_0^1 P_m P_n = delta / (2 m + 1) for odd m, n; int V_j V_k = delta.
      EXPECT_NEAR(mi.gram(mi.u(j), mi.u(k)), j == k ? 1.0 / (4 * j + 3) : 0.0, 1e-14) << j << k;
      EXPECT_NEAR(mi.gram(mi.v(j), mi.v(k)), j == k ? 1.0 : 0.0, 1e-14) << j << k;
    }
  }
  // int_0^1 P_m' P_n' = min(m, n) (min(m, n) + 1) / 2 for odd m, n.
  for (int j = 0; j < 10; ++j)
    for (int k = 0; k < 10; ++k) {
      const int m = 2 * std::min(j, k) + 1;
      EXPECT_NEAR(mi.a2(j, k), 0.5 * m * (m + 1), 1e-10 * m * m) << j << k;
    }
}

// The condition number of a tether's mass matrix M_t (Ddot, pitch, roll, modal rates) for the
// 20 km station tether at rest, from 1 to 10 modes per direction: 2.0e9 with one mode (the
// ratio of its rotational inertia m l^2 / 3 to its modal masses) and 2.7e10 with ten, measured.
// The shapes add a factor of 13, where the monomials xi^(2j-1) would add that of their Gram
// matrix 1/(2j + 2k - 1), a Hilbert-like matrix whose condition number is 2e12 at ten
// (printed below); the Legendre Gram block is diagonal, condition number 4 n - 1.
TEST(ModalIntegrals, MassMatrixStaysWellConditionedTo10Modes) {
  double cond1 = 0.0;
  for (int modes = 1; modes <= limits::kMaxModes; ++modes) {
    SystemSpec s = testing::stss3(20000.0, modes, FirstLinkMode::kPinned);
    const Model model = compile(s);
    Workspace ws(model);
    VecX y = initialState(model), ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, 0.0, y.data(), ydot.data()));
    const VecX ev = testing::symmetricEigenvalues(ws.data().links[1].M);
    const double cond = ev.maxCoeff() / ev.minCoeff();
    if (modes == 1) cond1 = cond;
    MatX hilbert(modes, modes);
    for (int j = 0; j < modes; ++j)
      for (int k = 0; k < modes; ++k) hilbert(j, k) = 1.0 / (2 * j + 2 * k + 3);
    const VecX hv = testing::symmetricEigenvalues(hilbert);
    std::printf("%2d modes per direction: cond(M_t) %.3g (monomial Gram: %.3g)\n", modes, cond,
                hv.maxCoeff() / hv.minCoeff());
    EXPECT_LT(cond, 20.0 * cond1) << modes;
  }
}

// Natural frequencies of the linearized state derivative at y0 [rad/s], ascending: the
// imaginary parts of the Jacobian's eigenvalues (central differences).
std::vector<double> frequencies(const Model& model, const VecX& y0) {
  const int n = model.stateSize();
  Workspace ws(model);
  MatX J(n, n);
  VecX yp = y0, fp(n), fm(n);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-7 * std::max(1.0, std::abs(y0[i]));
    yp[i] = y0[i] + h;
    evaluateDerivative(model, ws, 0.0, yp.data(), fp.data());
    yp[i] = y0[i] - h;
    evaluateDerivative(model, ws, 0.0, yp.data(), fm.data());
    yp[i] = y0[i];
    J.col(i) = (fp - fm) / (2 * h);
  }
  std::vector<double> w;
  for (const auto& ev : testing::eigenvalues(J))
    if (ev.imag() > 1e-9) w.push_back(ev.imag());
  std::sort(w.begin(), w.end());
  return w;
}

// First longitudinal frequency of a tether with a fixed root and a tip mass M, in free space
// (mu = 1e-3: no gravity, the 9e9 kg platform pinned to a straight orbit is the fixed root): the
// exact rod gives omega = beta sqrt(EA / rho) / l with beta tan beta = rho l / M. The Ritz
// values approach it from above as modes are added; one linear mode is EA / (l (M + rho l / 3)).
// l = 1 km, rho l / M = 0.0098 (500 kg tip), measured: omega_1 is off by 1.1e-6 with one mode and
// at the Jacobian's rounding (1e-11) from two on; omega_2 (the second root, pi < beta < 3 pi / 2)
// by 3.2e-2, 3.0e-4, 7.2e-7, 6.1e-10, 2.2e-13 with 2 to 6 modes, then rounding.
TEST(ModalIntegrals, LongitudinalFrequencyConvergesToTheExactRod) {
  const double l = 1000.0, rho = 4.9e-3, M = 500.0, EA = 61645.0, r = rho * l / M;
  double beta = std::sqrt(r);
  for (int it = 0; it < 50; ++it)  // Newton on beta tan beta - r
    beta -= (beta * std::tan(beta) - r) / (std::tan(beta) + beta / std::pow(std::cos(beta), 2));
  const double exact = beta * std::sqrt(EA / rho) / l;
  double beta2 = kPi + r / kPi;  // the second root, in (pi, 3 pi / 2)
  for (int it = 0; it < 50; ++it)
    beta2 -=
        (beta2 * std::tan(beta2) - r) / (std::tan(beta2) + beta2 / std::pow(std::cos(beta2), 2));
  const double exact2 = beta2 * std::sqrt(EA / rho) / l;
  double previous2 = 1e300;
  double previous = 1e300;
  for (int modes = 1; modes <= limits::kMaxModes; ++modes) {
    SystemSpec s = testing::stss3(l, 1, FirstLinkMode::kPinned);
    s.orbit.mu = 1e-3;
    s.links[0].rigid.mass = 9e9;
    s.links[0].rigid.inertia_cm = Vec3(1e11, 1e11, 1e11).asDiagonal();
    s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
    s.links[1].tether.damping = 0.0;
    s.links[1].tether.n_longitudinal = modes;
    s.links[1].tether.n_in_plane = s.links[1].tether.n_out_of_plane = 0;
    s.links[2].rigid.center_of_mass.setZero();
    const Model model = compile(s);
    const std::vector<double> w = frequencies(model, initialState(model));
    // In free space every other coordinate has a zero frequency: the nonzero ones are the
    // longitudinal modes.
    std::vector<double> longitudinal;
    for (double x : w)
      if (x > 1e-3) longitudinal.push_back(x);
    ASSERT_EQ(static_cast<int>(longitudinal.size()), modes);
    const double w1 = longitudinal[0], w2 = modes > 1 ? longitudinal[1] : 0.0;
    if (modes == 1)
      std::printf("%2d longitudinal modes: omega_1 %.12f rad/s (error %.2e), exact %.12f\n", modes,
                  w1, w1 / exact - 1.0, exact);
    else
      std::printf(
          "%2d longitudinal modes: omega_1 %.12f rad/s (error %.2e), omega_2 %.9f rad/s "
          "(exact %.9f, error %.2e)\n",
          modes, w1, w1 / exact - 1.0, w2, exact2, w2 / exact2 - 1.0);
    if (modes >= 2) {
      EXPECT_GE(w2, exact2 * (1 - 1e-9));
      EXPECT_LE(w2, previous2 * (1 + 1e-9));
      previous2 = w2;
    }
    EXPECT_GE(w1, exact * (1 - 1e-9)) << "Ritz: from above";
    EXPECT_LE(w1, previous * (1 + 1e-9)) << "Ritz: decreasing with more modes";
    EXPECT_NEAR(w1 / exact, 1.0, modes == 1 ? 2e-6 : 1e-9) << modes;
    if (modes >= 6) EXPECT_NEAR(w2 / exact2, 1.0, 1e-9) << modes;
    previous = w1;
  }
}

// First transverse (string) frequency of the 2 km station tether hanging in the gravity gradient
// below a 9e9 kg platform (pinned: a fixed root), 1 to 10 modes in every direction (the
// longitudinal ones carry the tension's variation along the tether, 1 %). Reference: a taut
// string fixed at both ends, omega = (pi / l) sqrt(T / rho) with the mean of the end tensions
// (4.06 N), which neglects the orbit's n^2 / omega^2 = 7e-4 and the tension's variation: 1e-2.
// The engine's value must settle as modes are added (measured: it moves by less than 1e-9 from
// 9 to 10 modes).
TEST(ModalIntegrals, TransverseFrequencySettlesNearTheString) {
  const double l = 2000.0, rho = 4.9e-3;
  double previous = 0.0, change = 1.0;
  for (int modes = 1; modes <= limits::kMaxModes; ++modes) {
    SystemSpec s = testing::stss3(l, modes, FirstLinkMode::kPinned);
    s.links[0].rigid.mass = 9e9;
    s.links[0].rigid.inertia_cm = Vec3(1e11, 1e11, 1e11).asDiagonal();
    s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
    s.links[1].tether.damping = 0.0;
    s.links[1].initial.longitudinal_equilibrium = true;
    s.links[2].rigid.center_of_mass.setZero();
    const Model model = compile(s);
    const VecX y0 = initialState(model);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    evaluateDerivative(model, ws, 0.0, y0.data(), ydot.data());
    const TetherOutputs o = tetherOutputs(model, ws, 1);
    const double string = kPi / l * std::sqrt(0.5 * (o.tension_base + o.tension_tip) / rho);
    double w = 0.0;
    for (double x : frequencies(model, y0))
      if (std::abs(x - string) < std::abs(w - string)) w = x;
    change = std::abs(w - previous) / w;
    std::printf(
        "%2d modes: first transverse frequency %.12f rad/s, string %.9f (ratio %.6f), "
        "change %.2e\n",
        modes, w, string, w / string, change);
    EXPECT_NEAR(w / string, 1.0, 1e-2) << modes;
    previous = w;
  }
  EXPECT_LT(change, 1e-9);
}

}  // namespace
}  // namespace tethys
