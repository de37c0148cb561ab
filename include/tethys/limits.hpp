// The limits of what tethys accepts (docs/scenario.md, "Limits"). Inputs outside them are refused
// before any work, with the key and its location: each bounds either the work a run can ask for
// (memory, time, disk) or the range where the models are meaningful and finite.
#pragma once

namespace tethys::limits {

inline constexpr int kMaxLinks = 10001;  // links in a chain (the benchmarks go to 1001)
/// Modes per direction: the shape families stay well-conditioned up to here
/// (docs/validation.md, mode convergence); the quartic strain tensor has n^4 entries.
inline constexpr int kMaxModes = 10;
/// Beads of a bead tether (theory.md 15). Its link's mass matrix is held as the other links'
/// are, dense (nv = 3 + 3 N square, and a copy in the Newton matrix): 18 MB at this count.
inline constexpr int kMaxBeads = 500;
/// Gauss nodes along a tether for the distributed forces (environment.tether_nodes; the automatic
/// count is 4 + 2 x kMaxModes at most).
inline constexpr int kMaxEnvironmentNodes = 64;
/// The largest dense analysis (tethys modes, tethys equilibria, initial: equilibrium): the
/// linearization's size 2 nq + na (configuration, rates and actuator states relative to the
/// orbital frame). Its matrices hold this squared and its eigen-solve costs this cubed; a longer
/// chain is refused up front (a 2001-link chain's modes ran out of memory after 69 s).
inline constexpr int kMaxDenseDimension = 2000;
inline constexpr long kMaxOutputRows = 10'000'000;  // duration / output interval
/// [bytes] the geometry file (docs/scenario.md, "Geometry"): records x record size
inline constexpr long kMaxGeometryBytes = 4L << 30;
/// [bytes] without geometry_interval_s, 1 record in 2^k output times keeps it within this
inline constexpr long kDefaultGeometryBytes = 1L << 30;
inline constexpr long kMaxSteps = 10'000'000'000;  // integrator.max_steps
/// Steps an explicit integrator needs per cycle of a prescribed sinusoid at least; a sinusoidal
/// offset with frequency f over the duration needs f * duration * this many steps.
inline constexpr double kStepsPerCycle = 20.0;

inline constexpr double kMaxMass = 1e12;           // [kg] per body
inline constexpr double kMaxInertia = 1e18;        // [kg m^2] per principal moment
inline constexpr double kMaxLengthScale = 1e8;     // [m] tether length, offsets, lever arms
inline constexpr double kMaxStiffness = 1e12;      // [N] EA
inline constexpr double kMaxDensity = 1e3;         // [kg/m]
inline constexpr double kMaxDamping = 10.0;        // [-] eta_d
inline constexpr double kMaxMu = 1e21;             // [m^3/s^2] (the Sun: 1.3e20)
inline constexpr double kMaxSemiMajorAxis = 1e12;  // [m]
inline constexpr double kMaxDuration = 1e10;       // [s] (317 years)
inline constexpr double kMinTolerance = 1e-15;     // rtol, atol: below rounding is meaningless
// A tether's validity (docs/theory.md 6): its length at every time, and the strain of its initial
// state (as given, or as its spin's pull estimates it). Eq. (18) is a linear elastic law in a
// small strain; tether materials (aramid, UHMWPE, steel) break below 5 %.
inline constexpr double kMinTetherLength = 1e-2;  // [m]
inline constexpr double kMaxInitialStrain = 0.1;  // [-]
// A controlled reel (theory.md 5.1): bounds of what is meaningful, far beyond any deployer.
inline constexpr double kMaxReelRate = 1e3;   // [m/s]
inline constexpr double kMaxReelAccel = 1e2;  // [m/s^2]
inline constexpr double kMaxReelTime = 1e6;   // [s] servo time constant
inline constexpr double kMaxReelForce = 1e9;  // [N] brake force, friction [N, N s/m]
// A body's actuators (theory.md 5.8).
inline constexpr int kMaxThrusters = 8;           // per body (a command's fixed slots)
inline constexpr double kMaxThrust = 1e7;         // [N] a thruster's schedule and F_max
inline constexpr double kMaxAttitudeGain = 1e15;  // [N m/rad], [N m s/rad] K_p, K_d
inline constexpr double kMaxTorque = 1e12;        // [N m] tau_max

}  // namespace tethys::limits
