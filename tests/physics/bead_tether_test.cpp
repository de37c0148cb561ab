// The bead tether (docs/theory.md 15): its order-N solve against the dense coupled system, its
// kinetic energy against the mass matrix, its invariants over a run, and its axial vibration
// against the closed forms of the spring-mass chain and of the continuous string it converges to.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "../support/dense_reference.hpp"
#include "../support/invariant_record.hpp"
#include "../support/random_chain.hpp"
#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/invariants.hpp"
#include "tethys/modes.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

// Random chains (free and pinned, every second tether of beads), each link's accelerations
// from the order-N sweep against the dense solve of M = J^T M_t J (tests/support/
// dense_reference.cpp, which maps a bead tether's state w_j to its v's Ddot + w_j). The bead
// link's M is diagonal (T 92, T 95), so the bound is the chains' usual 1e-9.
double worstAgainstDense(unsigned seed, bool pinned, bool environment) {
  std::mt19937 rng(seed);
  double worst = 0.0;
  int beads_seen = 0;
  for (int trial = 0; trial < 30; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 2 + static_cast<int>(rng() % 8);
    opt.pinned = pinned;
    opt.time_varying = false;
    SystemSpec spec = testing::randomChain(rng, opt);
    testing::withBeadTethers(spec, rng);
    if (environment) testing::withEveryEnvironmentModel(spec);  // (J2-J4 at the beads)
    const Model model = compile(spec);
    for (const LinkModel& lm : model.links) beads_seen += lm.isBeads();
    const VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    EXPECT_TRUE(evaluateDerivative(model, ws, 42.0, y.data(), ydot.data()));
    const VecX order_n = testing::stackedLinkAccelerations(model, ws);
    const VecX dense = testing::denseLinkAccelerations(model, ws);
    int r = 0;
    for (int k = 0; k < model.numLinks(); ++k) {
      const int nv = model.links[k].nv();
      const double rel = (order_n.segment(r, nv) - dense.segment(r, nv)).norm() /
                         (dense.segment(r, nv).norm() + 1e-300);
      worst = std::max(worst, rel);
      r += nv;
    }
  }
  EXPECT_GT(beads_seen, 20);
  return worst;
}

TEST(BeadTether, OrderNMatchesTheDenseSolve) {
  const double free = worstAgainstDense(1, false, false);
  const double pinned = worstAgainstDense(2, true, false);
  const double environment = worstAgainstDense(3, false, true);
  std::printf("order-N vs dense with bead tethers: free %.2e, pinned %.2e, J2-J4 %.2e\n", free,
              pinned, environment);
  EXPECT_LE(free, 1e-9);
  EXPECT_LE(pinned, 1e-9);
  EXPECT_LE(environment, 1e-9);
}

// The invariants' kinetic energy (sums over the beads, outputs/invariants.cpp) is the mass
// matrices' 1/2 v^T M v over the links (T 92 for the beads, T 2 and T 8 for the others).
TEST(BeadTether, KineticEnergyIsTheMassMatrixs) {
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 3 + static_cast<int>(rng() % 7);
    opt.time_varying = false;
    SystemSpec spec = testing::randomChain(rng, opt);
    testing::withBeadTethers(spec, rng);
    const Model model = compile(spec);
    const VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, 0.0, y.data(), ydot.data()));
    double quadratic = 0.0;
    for (const LinkCache& c : ws.data().links) quadratic += 0.5 * c.v.dot(c.M * c.v);
    const double kinetic = computeInvariants(model, ws).kinetic;
    worst = std::max(worst, std::abs(kinetic - quadratic) / quadratic);
  }
  std::printf("kinetic energy vs 1/2 v^T M v: %.2e\n", worst);
  EXPECT_LE(worst, 1e-12);
}

// A bead tether has no relative coordinates yet (theory.md 15.6): the linearization, and with it
// `tethys modes` and `tethys equilibria`, refuses it before any work, as a limit of the
// analysis (the command line's exit for bad input), not as an internal error.
TEST(BeadTether, TheLinearizationRefusesIt) {
  std::mt19937 rng(9);
  testing::RandomChainOptions opt;
  opt.time_varying = false;
  SystemSpec spec = testing::randomChain(rng, opt);
  testing::withBeadTethers(spec, rng);
  const Model model = compile(spec);
  EXPECT_THROW(linearize(model, 0.0, initialState(model)), AnalysisLimitError);
}

// A base, a bead tether and a tip body.
SystemSpec beadSystem(int beads, double length, double ea, double density, double base_mass,
                      double tip_mass, FirstLinkMode first_link) {
  SystemSpec s;
  s.name = "beads";
  s.orbit.semi_major_axis = kEarthRadius + 400e3;
  s.orbit.first_link = first_link;
  LinkSpec base;
  base.name = "base";
  base.kind = LinkKind::kRigid;
  base.rigid.mass = base_mass;
  base.rigid.inertia_cm = Mat3::Identity() * (0.1 * base_mass);
  LinkSpec line;
  line.name = "line";
  line.kind = LinkKind::kTether;
  line.tether.beads = beads;
  line.tether.n_longitudinal = line.tether.n_in_plane = line.tether.n_out_of_plane = 0;
  line.tether.ea = ea;
  line.tether.density = density;
  line.tether.length = Profile::constant(length);
  line.tether.tension_only = true;
  LinkSpec tip;
  tip.name = "tip";
  tip.kind = LinkKind::kRigid;
  tip.rigid.mass = tip_mass;
  tip.rigid.inertia_cm = Mat3::Identity() * (0.1 * tip_mass);
  s.links = {base, line, tip};
  return s;
}

// Energy and angular momentum of a free system over 600 s, by their deviations
// from the reference orbit's, relative to the motion about the centre of mass
// (tests/support/invariant_record: E(t) - E(0) against int (P - 2 W) dt by Simpson's rule over
// 0.5 s rows). The tether starts straight and unstretched, so its segments go slack and taut
// again as it vibrates about the tidal stretch (the tension-only springs' C^1 strain energy,
// T 93). Undamped, damped, and damped with drag at 250 km in Harris-Priester's atmosphere (its
// normal wind on each segment, T 94a) and J2.
TEST(BeadTether, ConservesEnergyAndMomentum) {
  for (const int variant : {0, 1, 2}) {
    SystemSpec spec = beadSystem(6, 500.0, 1e4, 0.01, 200.0, 50.0, FirstLinkMode::kFree);
    spec.links[1].tether.damping = variant == 0 ? 0.0 : 0.05;
    spec.links[1].initial.pitch = 20.0 * kDegToRad;
    spec.links[1].initial.roll = 5.0 * kDegToRad;
    if (variant == 2) {
      spec.orbit.semi_major_axis = kEarthRadius + 250e3;
      spec.orbit.inclination = 51.6 * kDegToRad;
      spec.environment.enabled = true;
      spec.environment.epoch = "2026-06-21T06:00:00Z";
      spec.environment.gravity = GravityModel::kZonal;
      spec.environment.zonal_degree = 2;
      spec.environment.atmosphere.model = AtmosphereModel::kHarrisPriester;
      spec.links[1].tether.drag_cd = 2.2;
      spec.links[1].tether.drag_diameter = 2e-3;
    }
    const Model model = compile(spec);
    SimulationSpec sim;
    sim.duration = 600.0;
    sim.output_interval = 0.5;
    sim.rtol = sim.atol = 1e-11;
    sim.method = IntegratorMethod::kExplicit;
    testing::InvariantRecord rec;
    double slack_rows = 0.0;
    const SimulationResult r =
        testing::recordRun(model, sim, rec, {}, [&](const Workspace& ws, const double*) {
          slack_rows += ws.data().links[1].beads.segments.strain.minCoeff() <= 0.0;
        });
    ASSERT_TRUE(r.ok) << r.error;
    const testing::InvariantRecord::Balance b = rec.balance(sim.output_interval);
    std::printf(
        "%s: energy balance %.2e of %.4g J (work %.4g J), angular momentum %.2e, rows "
        "with a slack segment %.0f of %zu\n",
        variant == 0   ? "undamped"
        : variant == 1 ? "damped"
                       : "damped, drag and J2",
        b.residual / rec.energy_rel0, rec.energy_rel0, b.work, rec.angmom_drift, slack_rows,
        rec.time.size());
    EXPECT_GT(slack_rows, 0.0);  // (the springs' kink is crossed)
    // (the drag's work, 1.8e4 J, is the orbit's decay: against it, as the environment's tests)
    EXPECT_LE(b.residual, variant == 2 ? 1e-8 * std::abs(b.work) : 1e-8 * rec.energy_rel0);
    if (variant > 0) {  // (what the balance closes to, against what damping and drag took)
      EXPECT_LT(b.work, 0.0);
      EXPECT_LE(b.residual, 1e-3 * std::abs(b.work));
    }
    if (variant < 2) EXPECT_LE(rec.angmom_drift, 1e-8);  // (drag and J2 exert a torque)
  }
}

// The first mode of a chain of N springs of stiffness k with masses rho L inside and rho L / 2 +
// M at the tip (T 91), fixed at the root (derived here): the inner beads' equations
// rho L w^2 phi_j = k (2 phi_j - phi_{j-1} - phi_{j+1}) hold for phi_j = sin(j theta) with
// w^2 = 4 k / (rho L) sin^2(theta / 2), and the tip's (rho L / 2 + M) w^2 phi_N = k (phi_N -
// phi_{N-1}) sets theta in (0, pi / (2 N)): the root of tipResidual, by bisection. Axially k =
// EA / L; across a segment stretched to L (1 + eps) by a tension T, k = T / (L (1 + eps)) (the
// geometric stiffness of T 98).
struct ChainMode {
  double theta = 0.0, omega = 0.0;  // [-], [rad/s]
};
ChainMode firstChainMode(int n, double length, double k, double rho, double tip_mass) {
  const double L = length / n;
  auto omega_sq = [&](double th) { return 4.0 * k / (rho * L) * std::pow(std::sin(th / 2), 2); };
  auto tipResidual = [&](double th) {
    return (rho * L / 2 + tip_mass) * omega_sq(th) * std::sin(n * th) -
           k * (std::sin(n * th) - std::sin((n - 1) * th));
  };
  double lo = 1e-9, hi = 0.5 * kPi / n;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (tipResidual(lo) * tipResidual(mid) <= 0.0 ? hi : lo) = mid;
  }
  return {0.5 * (lo + hi), std::sqrt(omega_sq(0.5 * (lo + hi)))};
}

// The continuous string's first mode with a tip mass M, fixed at the root: beta tan(beta) =
// rho l / M (the line's mass over the tip's), w = beta / t_c for a wave that crosses the line in
// t_c (a rod's axial modes, e.g. Meirovitch, Fundamentals of Vibrations, 2001, sec. 8.6; a taut
// string's transverse ones alike).
double stringFrequency(double mass_ratio, double crossing_time) {
  double lo = 1e-9, hi = 0.5 * kPi - 1e-12;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid * std::tan(mid) > mass_ratio ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi) / crossing_time;
}

// [rad/s] A chain's first mode in a run: a pinned 1e5 kg base, a tether of N beads pulled taut
// by a thruster of `pull` N on its 1 kg tip (along the local vertical, the tether's line),
// started at the uniform stretch F / EA with the chain's first mode on top, along the line
// (axial: a third of that stretch in strain) or across it in the orbit plane (transverse: 1e-3
// of the length at the tip), measured by the upward crossings of the tip's motion (its distance,
// or its offset across the line in the orbital frame) through its mean over 40 periods (10
// across; 0.4 % of a period between rows, linear interpolation).
double runChainFrequency(int n, double length, double ea, double rho, double tip_mass, double pull,
                         bool transverse) {
  SystemSpec spec = beadSystem(n, length, ea, rho, 1e5, tip_mass, FirstLinkMode::kPinned);
  ThrusterSpec thruster;
  thruster.name = "pull";
  thruster.thrust = Profile::constant(pull);
  spec.links[2].rigid.thrusters = {thruster};
  const Model model = compile(spec);
  VecX y = initialState(model);
  const LinkLayout& L = model.links[1].layout;
  const double stretch = pull / ea, segment = length / n;
  const double k = transverse ? pull / (segment * (1.0 + stretch)) : ea / segment;
  const ChainMode mode = firstChainMode(n, length, k, rho, tip_mass);
  const double amplitude =
      transverse ? 1e-3 * length / std::sin(n * mode.theta) : stretch / 3.0 * segment / mode.theta;
  for (int j = 0; j < n; ++j) {  // (the line lies along P's x at t = 0: pitch 0)
    const double x0 = (j + 1) * segment, along = x0 * (1.0 + stretch);
    const double shape = amplitude * std::sin((j + 1) * mode.theta);
    const double x = transverse ? along : along + shape;
    Vec3::Map(L.bead_offset.of(y.data()) + 3 * j) *= x / x0;
    Vec3::Map(L.bead_velocity.of(y.data()) + 3 * j) *= x / x0;  // (turning with the orbit frame)
    if (transverse) L.bead_offset.of(y.data())[3 * j + 1] += shape;
  }
  const double n_orbit = model.orbit.meanMotion(), period = 2.0 * kPi / mode.omega;
  SimulationSpec sim;
  sim.duration = (transverse ? 10.0 : 40.0) * period;
  sim.output_interval = period / 250.0;
  sim.rtol = sim.atol = 1e-11;
  sim.method = IntegratorMethod::kExplicit;
  std::vector<double> t_rows, tip;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* yy) {
    const Vec3 s = Vec3::Map(L.bead_offset.of(yy) + 3 * (n - 1));
    t_rows.push_back(t);  // (the orbital frame's y turns at n about z)
    tip.push_back(transverse ? s.dot(Vec3(-std::sin(n_orbit * t), std::cos(n_orbit * t), 0.0))
                             : s.norm());
    return true;
  };
  const SimulationResult r = simulate(model, sim, y, cb);
  EXPECT_TRUE(r.ok) << r.error;
  double mean = 0.0;
  for (double x : tip) mean += x / static_cast<double>(tip.size());
  std::vector<double> up;
  for (size_t i = 1; i < tip.size(); ++i)
    if (tip[i - 1] < mean && tip[i] >= mean)
      up.push_back(t_rows[i - 1] +
                   (mean - tip[i - 1]) / (tip[i] - tip[i - 1]) * (t_rows[i] - t_rows[i - 1]));
  EXPECT_GE(up.size(), transverse ? 8u : 30u);
  return 2.0 * kPi * static_cast<double>(up.size() - 1) / (up.back() - up.front());
}

// The run's first mode is the spring-mass chain's (the derivative's springs and masses are
// T 91-T 94's), and the chain's converges to the continuous string's at second order in 1/N
// (the error falls by 4 per doubling). Axial: a 100 m tether, EA 1000 N, 10 g/m, a 1 kg tip
// pulled by 1 N (rho l / M = 1: beta = 0.8603, w = 2.7206 rad/s). Transverse: EA 1e5 N and a
// 100 N pull (c = sqrt(T / (rho (1 + eps))) = 99.95 m/s across the stretched line, w = 0.8599
// rad/s, far above the orbit's n = 1.1e-3 rad/s).
void checkChainModes(bool transverse, std::initializer_list<int> bead_counts) {
  const double l = 100.0, rho = 0.01, tip = 1.0;
  const double ea = transverse ? 1e5 : 1e3, pull = transverse ? 100.0 : 1.0;
  const double eps = pull / ea;
  // (across: the wave runs sqrt(T (1 + eps) / rho) along the stretched l (1 + eps))
  const double crossing =
      transverse ? l * (1.0 + eps) / std::sqrt(pull * (1.0 + eps) / rho) : l / std::sqrt(ea / rho);
  const double string = stringFrequency(rho * l / tip, crossing);
  double previous_error = 0.0;
  for (const int n : bead_counts) {
    const double k = transverse ? pull / (l / n * (1.0 + eps)) : ea / (l / n);
    const double chain = firstChainMode(n, l, k, rho, tip).omega;
    const double run = runChainFrequency(n, l, ea, rho, tip, pull, transverse);
    const double error = (chain - string) / string;
    std::printf(
        "%s, N = %2d: run %.7f, chain %.7f, string %.7f rad/s: run vs chain %.1e, chain vs "
        "string %.3e%s\n",
        transverse ? "transverse" : "axial", n, run, chain, string, std::abs(run - chain) / chain,
        error,
        previous_error != 0.0 ? (" (ratio " + std::to_string(previous_error / error) + ")").c_str()
                              : "");
    // (measured: 9e-8 axially, 2.6e-6 across: the orbit's terms of order (n / w)^2, 1.7e-6)
    EXPECT_LE(std::abs(run - chain) / chain, transverse ? 1e-5 : 1e-6);
    if (previous_error != 0.0) EXPECT_NEAR(previous_error / error, 4.0, 0.1);
    previous_error = error;
  }
}

TEST(BeadTether, AxialFrequencyIsTheChainsAndConvergesToTheString) {
  checkChainModes(false, {4, 8, 16, 32});
}

TEST(BeadTether, TransverseFrequencyIsTheChainsAndConvergesToTheString) {
  checkChainModes(true, {4, 8});
}

// A snap: a taut, unstretched line and its 1 kg tip moving outward at v0 = 4 m/s from a pinned
// base whose exit holds it still from t = 0 (a deployment stopped hard). The continuous string's
// closed form (derived here from the Riemann invariants u -+ T / (rho c) of rho u_t = T_x, T_t =
// EA u_x, c = sqrt(EA / rho), which keep their values along dx/dt = +-c): the root reads
// T = rho c v0 from t = 0; the front reaches the tip at l / c, which the mass holds at first, so
// the tip's tension jumps to 2 rho c v0 and decays as exp(-rho c (t - l/c) / M); what it reflects
// returns to the root at 2 l / c, where the tension becomes rho c v0 (4 exp(-rho c (t - 2l/c) / M)
// - 1). A 1 km line of 0.19 g/m, EA 20 kN (c = 10.26 km/s, rho c v0 = 7.80 N) in 200 beads.
TEST(BeadTether, SnapLoadsAreTheStringsClosedForm) {
  const double l = 1000.0, ea = 2e4, rho = 1.9e-4, tip = 1.0, v0 = 4.0;
  const int n = 200;
  const Model model = compile(beadSystem(n, l, ea, rho, 1e5, tip, FirstLinkMode::kPinned));
  VecX y = initialState(model);
  const LinkLayout& L = model.links[1].layout;
  for (int j = 0; j < n; ++j) {  // (the line lies along P's x at t = 0: pitch 0)
    Vec3::Map(L.bead_velocity.of(y.data()) + 3 * j) += v0 * Vec3::UnitX();
  }
  const double c = std::sqrt(ea / rho), T1 = rho * c * v0, transit = l / c, decay = tip / (rho * c);
  SimulationSpec sim;
  sim.duration = 2.8 * transit;
  sim.output_interval = transit / 500.0;
  sim.rtol = sim.atol = 1e-10;
  sim.method = IntegratorMethod::kExplicit;
  Workspace ws(model);
  std::vector<double> t_rows, root, end;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* yy) {
    VecX ydot(model.stateSize());
    evaluateDerivative(model, ws, t, yy, ydot.data());
    t_rows.push_back(t);
    root.push_back(ws.data().links[1].beads.segments.tension[0]);
    end.push_back(ws.data().links[1].beads.segments.tension[n - 1]);
    return true;
  };
  const SimulationResult r = simulate(model, sim, y, cb);
  ASSERT_TRUE(r.ok) << r.error;
  // The run's mean over [a, b] transits of a series against the closed form's.
  auto window = [&](const std::vector<double>& series, double a, double b, auto closed) {
    double run = 0.0, form = 0.0;
    int count = 0;
    for (size_t i = 0; i < t_rows.size(); ++i)
      if (t_rows[i] >= a * transit && t_rows[i] <= b * transit) {
        run += series[i];
        form += closed(t_rows[i]);
        ++count;
      }
    return std::pair{run / count, form / count};
  };
  const auto [root_first, root_first_form] = window(root, 0.2, 1.8, [&](double) { return T1; });
  const auto [tip_held, tip_held_form] =
      window(end, 1.2, 1.8, [&](double t) { return 2.0 * T1 * std::exp(-(t - transit) / decay); });
  const auto [root_back, root_back_form] = window(root, 2.2, 2.7, [&](double t) {
    return T1 * (4.0 * std::exp(-(t - 2.0 * transit) / decay) - 1.0);
  });
  double arrival = 0.0;  // the front's half height at the tip
  for (size_t i = 1; i < t_rows.size() && arrival == 0.0; ++i)
    if (end[i] >= T1)
      arrival =
          t_rows[i - 1] + (T1 - end[i - 1]) / (end[i] - end[i - 1]) * (t_rows[i] - t_rows[i - 1]);
  std::printf(
      "snap: front at the tip after %.5f s (l / c %.5f s); root %.4f N (string %.4f), "
      "tip %.4f N (%.4f), root after the reflection %.4f N (%.4f)\n",
      arrival, transit, root_first, root_first_form, tip_held, tip_held_form, root_back,
      root_back_form);
  // (measured: the front 0.6 % late, the lattice's dispersion; the plateaus within 6e-5, 6e-4
  // and 5e-4)
  EXPECT_NEAR(arrival / transit, 1.0, 0.01);
  EXPECT_NEAR(root_first / root_first_form, 1.0, 1e-3);
  EXPECT_NEAR(tip_held / tip_held_form, 1.0, 2e-3);
  EXPECT_NEAR(root_back / root_back_form, 1.0, 2e-3);
}

// A light line with implicit steps (T 99): a 1 km, 0.19 g/m line (EA 20 kN, damping 0.1) of 10
// beads between a 4 kg base, pinned, and a 1 kg tip, pitched 10 deg, over 500 s at rtol = atol
// = 1e-7. The implicit method steps over the axial vibration (2c / L = 205 rad/s) where the
// explicit one resolves it; both follow the same libration: the tip's offset from the exit at
// the end agrees to 1e-5 of the length.
TEST(BeadTether, ImplicitRunFollowsTheExplicitOne) {
  SystemSpec spec = beadSystem(10, 1000.0, 2e4, 1.9e-4, 4.0, 1.0, FirstLinkMode::kPinned);
  spec.links[1].tether.damping = 0.1;
  spec.links[1].initial.pitch = 10.0 * kDegToRad;
  const Model model = compile(spec);
  const VecX y0 = initialState(model);
  const StateSlice& beads = model.links[1].layout.bead_offset;
  auto tipOffset = [&](IntegratorMethod method, long& steps) {
    SimulationSpec sim;
    sim.duration = 500.0;
    sim.output_interval = 50.0;
    sim.rtol = sim.atol = 1e-7;
    sim.method = method;
    Vec3 tip = Vec3::Zero();
    SimulationCallbacks cb;
    cb.output = [&](double, const double* y) {
      tip = Vec3::Map(y + beads.end() - 3);
      return true;
    };
    const SimulationResult r = simulate(model, sim, y0, cb);
    EXPECT_TRUE(r.ok) << r.error;
    steps = r.steps;
    return tip;
  };
  long explicit_steps = 0, implicit_steps = 0;
  const Vec3 by_explicit = tipOffset(IntegratorMethod::kExplicit, explicit_steps);
  const Vec3 by_implicit = tipOffset(IntegratorMethod::kImplicit, implicit_steps);
  const double difference = (by_implicit - by_explicit).norm() / 1000.0;
  std::printf(
      "light line over 500 s: tip offsets differ by %.2e of the length; %ld explicit "
      "steps, %ld implicit\n",
      difference, explicit_steps, implicit_steps);
  EXPECT_LE(difference, 1e-5);
}

}  // namespace
}  // namespace tethys
