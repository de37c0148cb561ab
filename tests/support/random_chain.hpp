// Random chains and states for consistency tests (deterministic seeds).
#pragma once

#include <random>

#include "tethys/model.hpp"

namespace tethys::testing {

struct RandomChainOptions {
  int links = 3;
  bool pinned = false;
  bool time_varying = true;  // deploying tethers and sinusoidal offsets
  int max_modes = 3;
  /// If > 0, every tether has exactly this many modes in each direction (instead of a random
  /// count up to max_modes per direction).
  int modes_each = 0;
};

/// A vector from three draws of `draw()`, sequenced: the arguments of Vec3(d(), d(), d()) are
/// evaluated in an unspecified order, which g++ and clang++ choose differently, so that a seeded
/// test's input would depend on the compiler. The draws go to z, y, x in that order: the order
/// g++ gives those arguments, in which the seeded tests were written and their bounds measured.
template <class Draw>
Vec3 drawVec3(Draw&& draw) {
  const double z = draw();
  const double y = draw();
  const double x = draw();
  return Vec3(x, y, z);
}
/// A unit quaternion from four draws to z, y, x, w in that order (as drawVec3), normalised
/// (from Gaussian draws: a uniformly distributed rotation).
template <class Draw>
Quat drawQuat(Draw&& draw) {
  const Vec3 v = drawVec3(draw);
  const double w = draw();
  return Quat(w, v.x(), v.y(), v.z()).normalized();
}

SystemSpec randomChain(std::mt19937& rng, const RandomChainOptions& opt);
/// Every other tether of the spec (the first, the third, ...) made a bead tether of 1 to 8 beads
/// at its length at t = 0 (theory.md 15).
void withBeadTethers(SystemSpec& spec, std::mt19937& rng);
/// A random chain of `links` links with constant lengths and offsets and exactly `modes` modes
/// per direction in every tether.
SystemSpec constantChain(std::mt19937& rng, int links, int modes);
/// The benchmarks' chain: `links` links (seed 42), every tether with `modes` modes per direction.
SystemSpec benchmarkChain(int links, int modes);
/// The chain of bench/scenarios/chain-21-*.yaml with `links` links (what
/// tests/support/chain_scenario.py's chain_yaml writes as YAML): pinned at 400 km, bodies of
/// 100 kg (inertia diag(20, 30, 40) kg m^2) and tethers of 1 km (EA 20 kN, 5 g/m, damping 0.01)
/// alternating, `modes` modes per direction, each tether at its static stretch with its first
/// transverse modes deflected, pitch and roll offsets of a few degrees.
SystemSpec stiffChain(int links, int modes);
/// The one-reel benchmark: benchmarkChain(links, 1) whose first tether pays out at 0.1 m/s,
/// prescribed (reel_mode 0), under rate control (1) or under tension control with the linear
/// tension law (2); the deployers of docs/performance.md 4a under tension control: the tracking
/// law (3), the tracking law on a capstan brake (4), the tracking law with an integral and an
/// actuator lag (5), a motor under the linear tension law (6). The other tethers stay prescribed.
SystemSpec oneReelChain(int links, int reel_mode);
/// A body's actuators on every body of a chain (docs/performance.md 4a): 1 a throttled 0.1 N
/// thruster off the centre of mass; 2 and an orbital attitude hold; 3 and an on/off thruster.
void withBodyActuators(SystemSpec& spec, int level);
/// A bare aluminium tape (20 mm x 50 um, 3.5e7 S/m) with a 20 V contactor at its tip, O+ ions
/// (theory.md 11.9).
BareConductor bareTape();
/// A Chapman F layer (theory.md T 90): 1e12 per m^3 at 300 km under an overhead Sun, a 60 km
/// scale height, a tenth of it by night.
IonosphereSpec chapmanIonosphere();
/// Turns every environment model on (theory.md 11): J2-J4, the Harris-Priester atmosphere with
/// drag on every body and tether, IGRF-14 to degree 13 and a current in every tether (by a
/// profile, by the ohmic law and collected by a bare tape from a Chapman ionosphere, in turn).
void withEveryEnvironmentModel(SystemSpec& spec);
/// The environment levels of the benchmarks (docs/performance.md 4b) on an inclined (0.9 rad)
/// orbit: 0 bare; 1 J2-J4; 2 and drag on every body (Cd 2.2, 2 m^2) and tether (Cd 2.2, 1 mm) in
/// the Harris-Priester atmosphere; 3 and 1 A in every tether in IGRF-14's tilted dipole (every
/// model on); 4 the same with the degree-13 field; 5 level 3 with a libration limit on every
/// current (T 83); 6 level 2 in NRLMSISE-00 (T 86) instead of Harris-Priester; 7 level 3 with
/// bare tapes collecting from a Chapman ionosphere (T 87-T 90) instead of 1 A.
void withBenchmarkEnvironment(SystemSpec& spec, int level);
/// A random state near a circular orbit (positions from the orbit, random attitudes, modes, rates).
VecX randomState(const Model& model, std::mt19937& rng);
/// Random symmetric positive-definite inertia with products, satisfying the triangle inequality.
Mat3 randomInertia(std::mt19937& rng, double scale);

}  // namespace tethys::testing
