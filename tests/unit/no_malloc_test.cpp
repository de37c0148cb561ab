// The state-derivative evaluation allocates no memory once the workspace exists. This
// executable replaces the C library's allocation functions (malloc, calloc, realloc,
// posix_memalign, aligned_alloc, memalign: every heap allocation of the process, Eigen's and
// operator new's among them) by ones that count and then call glibc's own, and checks the count
// over evaluations. It links the library as every other test does.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "chain/newton_matrix.hpp"
#include "tethys/dynamics.hpp"

static std::atomic<long> g_allocations{0};

// glibc's allocator under its exported internal names (what the replacements forward to).
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);

void* malloc(size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(size_t count, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, n);
}
void* realloc(void* p, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* memalign(size_t alignment, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(size_t alignment, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, size_t alignment, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : ENOMEM;
}
}

namespace tethys {
namespace {

void* volatile g_escape;  // (allocations the compiler may not elide)

// The count sees every way the process allocates: the test of the test.
TEST(NoMalloc, TheCounterSeesEveryKindOfAllocation) {
  const long before = g_allocations.load();
  g_escape = std::malloc(24);
  std::free(g_escape);
  g_escape = std::calloc(3, 8);
  g_escape = std::realloc(g_escape, 4096);
  std::free(g_escape);
  void* aligned = nullptr;
  ASSERT_EQ(posix_memalign(&aligned, 64, 128), 0);
  g_escape = aligned;
  std::free(g_escape);
  g_escape = std::aligned_alloc(64, 128);
  std::free(g_escape);
  int* boxed = new int(3);
  g_escape = boxed;
  delete boxed;
  VecX big = VecX::Random(1000);  // (Eigen's aligned allocation)
  g_escape = big.data();
  EXPECT_GE(g_allocations.load() - before, 7);
}

// Allocations of three evaluations after a warm-up one.
long allocationsOfEvaluations(const Model& model, Workspace& ws, const VecX& y) {
  VecX ydot(model.stateSize());
  evaluateDerivative(model, ws, 1.0, y.data(), ydot.data());  // warm up
  const long before = g_allocations.load();
  for (int i = 0; i < 3; ++i) evaluateDerivative(model, ws, 2.0 + i, y.data(), ydot.data());
  return g_allocations.load() - before;
}

void expectNoAllocation(bool pinned, int links, int modes, unsigned seed,
                        bool environment = false) {
  std::mt19937 rng(seed);
  testing::RandomChainOptions opt;
  opt.links = links;
  opt.pinned = pinned;
  opt.max_modes = modes;
  SystemSpec spec = testing::randomChain(rng, opt);
  if (environment) testing::withEveryEnvironmentModel(spec);  // (theory.md 11)
  const Model model = compile(spec);
  const VecX y = testing::randomState(model, rng);
  Workspace ws(model);
  EXPECT_EQ(allocationsOfEvaluations(model, ws, y), 0) << links << " links, pinned " << pinned;
}

TEST(NoMalloc, FreeChainsWithModes) {
  for (int n : {1, 2, 3, 5, 9}) expectNoAllocation(false, n, 3, 10 + n);
}
TEST(NoMalloc, PinnedChainsWithModes) {
  for (int n : {1, 3, 7}) expectNoAllocation(true, n, 2, 20 + n);
}
TEST(NoMalloc, RigidRodTethers) {
  expectNoAllocation(false, 5, 0, 31);
}
TEST(NoMalloc, EnvironmentOn) {
  for (int n : {1, 3, 6}) expectNoAllocation(false, n, 3, 40 + n, true);
}
// A reel under rate control with a law that reads the chain through Workspace::link.
TEST(NoMalloc, ControlledReel) {
  SystemSpec s = testing::stss3(1000.0, 2, FirstLinkMode::kFree);
  s.links[1].tether.reel.mode = ReelMode::kRate;
  s.links[1].tether.reel.max_length = 2000.0;
  s.links[1].tether.reel.initial_rate = -0.5;
  const Model model = compile(s);
  const ControlFunction law = [](double, const Model&, const Workspace& ws,
                                 std::vector<ActuatorCommand>& c) {
    const LinkView tether = ws.link("tether");
    c[1].reel_rate = -1e-3 * tether.length + 0.1 * tether.modal[0];
  };
  Workspace ws(model, {}, law);
  EXPECT_EQ(allocationsOfEvaluations(model, ws, initialState(model)), 0);
}
// Reels under tension control with the built-in laws: one (the scalar solve) and two (the m x m
// solve), a tension-only tether among them (the quadrature form of dV_e/dl), a rate reel
// with the exponential law, and an attachment driven by the libration law.
TEST(NoMalloc, TensionReelsAndBuiltInLaws) {
  for (const int reels : {1, 2}) {
    SystemSpec s = testing::stss3(1000.0, 2, FirstLinkMode::kFree);
    LinkSpec tether2 = s.links[1], body2 = s.links[2];
    tether2.name = "tether2";
    body2.name = "body2";
    s.links.push_back(tether2);
    s.links.push_back(body2);
    for (int k : {1, 3}) {
      ReelSpec& reel = s.links[k].tether.reel;
      reel.max_length = 2000.0;
      reel.min_length = 100.0;
      reel.initial_rate = 0.3;
      const bool tension = k == 1 || reels == 2;
      reel.mode = tension ? ReelMode::kTension : ReelMode::kRate;
      if (tension) {
        reel.law.kind = ReelLawKind::kLinearTension;
        reel.law.linear_tension = {Profile::constant(1500.0), 0.0, 4.0, 3.0, 1.0};
        reel.spool_mass = 10.0;
        reel.coulomb = 0.1;
      } else {
        reel.law.kind = ReelLawKind::kExponentialRate;
        reel.law.exponential = {0.2, 500.0, 0.5, 1.0};
      }
    }
    s.links[3].tether.tension_only = true;
    s.links[3].offset_control.enabled = true;  // and a driven attachment with its law
    s.links[3].offset_control.law.kind = OffsetLawKind::kLibrationPD;
    s.links[3].offset_control.law.libration = {10.0, 100.0, 10.0, 100.0};
    const Model model = compile(s);
    Workspace ws(model);
    EXPECT_EQ(allocationsOfEvaluations(model, ws, initialState(model)), 0) << reels << " reels";
  }
}

// The reels that stick and slip and the tracking law (theory.md 5.6, 5.7, T 78): a passive brake
// slipping, a stationary spool's capstan under the tracking law, and a rate reel tracking (one
// reel each), stuck and slipping.
TEST(NoMalloc, LatchingReelsAndTracking) {
  for (const int kind : {0, 1, 2}) {
    for (const bool stuck : {false, true}) {
      SystemSpec s = testing::stss3(1000.0, 1, FirstLinkMode::kFree);
      ReelSpec& reel = s.links[1].tether.reel;
      reel.max_length = 20000.0;
      reel.min_length = 100.0;
      reel.initial_rate = stuck ? 0.0 : 0.3;
      reel.mode = kind == 2 ? ReelMode::kRate : ReelMode::kTension;
      if (kind == 0) {
        reel.brake = ReelBrake::kPassive;
        reel.static_friction = 0.5;
        reel.coulomb = 0.2;
      }
      if (kind == 1) {
        reel.brake = ReelBrake::kCapstan;
        reel.capstan.unwinding_tension = 0.1;
        reel.capstan.friction_coefficient = 0.2;
        reel.capstan.core_radius = 0.05;
        reel.capstan.outer_radius = 0.15;
      }
      if (kind != 0) {
        reel.law.kind = ReelLawKind::kTracking;
        reel.law.tracking.reference = Profile::linear(1000.0, 2000.0, 1000.0);
        reel.law.tracking.length_gain = 3.0;
        reel.law.tracking.rate_gain = kind == 2 ? 0.0 : 2.0;
        reel.law.tracking.integral_gain = 0.5;  // (its integral state, T 78a)
      }
      const Model model = compile(s);
      Workspace ws(model);
      EXPECT_EQ(allocationsOfEvaluations(model, ws, initialState(model)), 0)
          << kind << (stuck ? " stuck" : " slipping");
    }
  }
}

// A body's thrusters (scheduled) and attitude hold (saturated, with a deadband), in both frames
// (theory.md 5.8).
TEST(NoMalloc, ThrustersAndAttitudeHolds) {
  for (const AttitudeFrame frame : {AttitudeFrame::kOrbital, AttitudeFrame::kInertial}) {
    SystemSpec s = testing::stss3(1000.0, 1, FirstLinkMode::kFree);
    ThrusterSpec th;
    th.name = "a";
    th.point_B = Vec3(0.1, 0.2, 0.3);
    th.thrust = Profile::table({0.0, 10.0, 20.0}, {0.0, 1.0, 0.5});
    s.links[2].rigid.thrusters = {th, th};
    s.links[2].rigid.thrusters[1].name = "b";
    AttitudeHoldSpec& h = s.links[0].rigid.attitude_hold;
    h.enabled = true;
    h.frame = frame;
    h.stiffness = Vec3::Constant(1e3);
    h.damping = Vec3::Constant(1e4);
    h.max_torque = Vec3::Constant(0.1);
    h.deadband = 1e-3;
    h.pitch = 0.1;
    const Model model = compile(s);
    Workspace ws(model);
    EXPECT_EQ(allocationsOfEvaluations(model, ws, initialState(model)), 0);
  }
}

// The benchmarks' deployers (a capstan under the tracking law; the tracking law with an
// integral and an actuator lag), on/off thrusters and holds on every body, and the all-on
// environment with a libration-limited current whose field the velocity pass computes (theory.md
// 5.3, 5.7, 5.8, 11.5).
TEST(NoMalloc, DeployersPulsesAndLimitedCurrents) {
  for (const int reel : {4, 5}) {
    SystemSpec s = testing::oneReelChain(11, reel);
    testing::withBodyActuators(s, 3);
    testing::withBenchmarkEnvironment(s, 5);
    const Model model = compile(s);
    std::mt19937 rng(3);
    const VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    EXPECT_EQ(allocationsOfEvaluations(model, ws, y), 0) << "reel " << reel;
  }
}

// The implicit method's Newton matrix (theory.md 14): a set-up (capture and factor) and solves,
// after the one that sized its scratch, allocate nothing either.
TEST(NoMalloc, NewtonMatrix) {
  for (const bool tension_only : {false, true}) {
    std::mt19937 rng(51);
    testing::RandomChainOptions opt;
    opt.links = 7;
    opt.modes_each = 2;
    SystemSpec spec = testing::randomChain(rng, opt);
    for (LinkSpec& l : spec.links) l.tether.tension_only = tension_only;
    const Model model = compile(spec);
    const VecX y = testing::randomState(model, rng);
    Workspace ws(model);
    VecX ydot(model.stateSize()), r = VecX::Ones(model.stateSize()), z(model.stateSize());
    detail::NewtonMatrix P(model);
    auto cycle = [&](double gamma) {
      evaluateDerivative(model, ws, 1.0, y.data(), ydot.data());
      P.capture(ws);
      P.factor(gamma);
      P.solve(y.data(), r.data(), z.data());
    };
    cycle(0.1);  // warm up
    const long before = g_allocations.load();
    for (double gamma : {0.2, 1.0, 5.0}) cycle(gamma);
    EXPECT_EQ(g_allocations.load() - before, 0) << "tension_only " << tension_only;
  }
}

}  // namespace
}  // namespace tethys
