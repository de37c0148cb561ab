// Prescribed functions of time: tether lengths l(t) and attachment offsets d(t).
// They are evaluated with their first two derivatives, never integrated (docs/theory.md sections 1
// and 4.3).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "tethys/types.hpp"

namespace tethys {

/// How close [s] a time must be to a breakpoint b to count as landing on it:
/// 1e-12 max(1, |b|), a few hundred ulps of b (an integrator stopping at b may land an ulp away).
inline double breakpointTolerance(double b) {
  return 1e-12 * std::max(1.0, std::abs(b));
}

/// Which one-sided limit a profile gives at a breakpoint, where its derivatives jump. An
/// integration segment that ends at a breakpoint is evaluated from before it; every other
/// caller (outputs, the next segment, a library user) gets the limit from after it.
enum class ProfileSide {
  kAfter,   // the limit from after t (the default)
  kBefore,  // the limit from before t
};

/// Value and first two time derivatives of a prescribed scalar.
struct ProfileSample {
  double value = 0.0;  // [unit]
  double rate = 0.0;   // [unit/s]
  double accel = 0.0;  // [unit/s^2]
};

/// A scalar function of time.
///   constant:    value
///   linear:      from -> to at a uniform rate over [start, start + duration], held outside
///   exponential: from * exp(c (t - start)), c = ln(to/from)/duration, held outside
///   smooth:      from + (to - from) s(tau), s = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero rate and
///                acceleration at both ends), held outside
///   sinusoidal:  mean + amplitude sin(2 pi frequency (t - start) + phase)
///   table:       clamped cubic spline through (time, value) with zero end slopes (C2 inside the
///                table, held constant outside it)
class Profile {
 public:
  enum class Kind { kConstant, kLinear, kExponential, kSmooth, kSinusoidal, kTable };

  static Profile constant(double value);
  static Profile linear(double from, double to, double duration, double start = 0.0);
  static Profile exponential(double from, double to, double duration, double start = 0.0);
  static Profile smooth(double from, double to, double duration, double start = 0.0);
  static Profile sinusoidal(double mean, double amplitude, double frequency_hz, double phase_rad,
                            double start = 0.0);
  /// Throws SpecError (without a key: the caller knows it) unless times are strictly increasing
  /// and sizes match (>= 2). The other factories throw it for a non-positive duration, an
  /// exponential between values not both positive, and a negative or non-finite frequency.
  static Profile table(std::vector<double> times, std::vector<double> values);

  /// Value and derivatives at t. At a breakpoint (within breakpointTolerance) the derivatives
  /// jump: `side` says which one-sided limit to return.
  ProfileSample operator()(double t, ProfileSide side = ProfileSide::kAfter) const {
    if (paused_) return pausedSample();
    if (kind_ == Kind::kConstant) return {a_, 0.0, 0.0};  // (most attachments: no call)
    return sample(t - delay_, side);
  }
  Kind kind() const { return kind_; }
  bool isConstant() const { return kind_ == Kind::kConstant; }
  /// [Hz] of a sinusoid; 0 for every other kind.
  double frequency() const { return kind_ == Kind::kSinusoidal ? freq_ : 0.0; }
  /// Jump of the rate at t: rate(t+) - rate(t-) (nonzero at the ends of linear and exponential
  /// profiles).
  double rateJump(double t) const;
  /// Times where a derivative is discontinuous; the integrator stops there.
  std::vector<double> breakpoints() const;
  /// Smallest and largest value taken for t >= start of simulation (exact for these kinds).
  double minValue() const;
  double maxValue() const;

  /// The profile paused at t: its value there from then on, at rest (a reel locked by an
  /// event, docs/theory.md 7.3). A paused profile is unchanged by a second pause.
  Profile pausedAt(double t) const;
  /// A paused profile resumed at t: it goes on from where it was paused, delayed by the pause
  /// (the same values, later). An unpaused profile is returned unchanged.
  Profile resumedAt(double t) const;
  bool paused() const { return paused_; }

 private:
  ProfileSample sample(double s, ProfileSide side) const;  // at the profile's own time s
  ProfileSample pausedSample() const;                      // held: its value at the pause
  std::pair<double, double> sampledRange() const;          // a table's (min, max), sampled
  ProfileSample ramp(double t, bool left_limit) const;     // linear, exponential, smooth
  ProfileSample spline(double t, bool left_limit) const;   // table
  Kind kind_ = Kind::kConstant;
  double a_ = 0.0, b_ = 0.0, duration_ = 0.0, start_ = 0.0, freq_ = 0.0, phase_ = 0.0;
  std::vector<double> t_, y_, m_;  // table knots, values, second derivatives of the spline
  // Pauses (theory.md 7.3): the profile's own time is t - delay_, or paused_at_ while paused.
  double delay_ = 0.0;  // [s] the pauses so far
  bool paused_ = false;
  double paused_at_ = 0.0;  // [s] its own time at the pause
};

/// A vector function of time, one Profile per component (expressed in the parent link's frame).
struct VectorProfile {
  Profile x = Profile::constant(0.0), y = Profile::constant(0.0), z = Profile::constant(0.0);
  static VectorProfile constant(const Vec3& v);
  void evaluate(double t, Vec3& value, Vec3& rate, Vec3& accel,
                ProfileSide side = ProfileSide::kAfter) const;
  bool isConstant() const { return x.isConstant() && y.isConstant() && z.isConstant(); }
  std::vector<double> breakpoints() const;
};

}  // namespace tethys
