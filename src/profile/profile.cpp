#include "tethys/profile.hpp"

#include <algorithm>
#include <cmath>
#include "tethys/errors.hpp"

namespace tethys {

Profile Profile::constant(double value) {
  Profile p;
  p.kind_ = Kind::kConstant;
  p.a_ = value;
  return p;
}

static void requirePositiveDuration(double duration) {
  if (!(duration > 0.0)) throw SpecError("", "profile duration must be positive");
}

Profile Profile::linear(double from, double to, double duration, double start) {
  requirePositiveDuration(duration);
  Profile p;
  p.kind_ = Kind::kLinear;
  p.a_ = from;
  p.b_ = to;
  p.duration_ = duration;
  p.start_ = start;
  return p;
}

Profile Profile::exponential(double from, double to, double duration, double start) {
  requirePositiveDuration(duration);
  if (!(from > 0.0 && to > 0.0))
    throw SpecError("", "exponential profile needs positive from and to values");
  Profile p = linear(from, to, duration, start);
  p.kind_ = Kind::kExponential;
  return p;
}

Profile Profile::smooth(double from, double to, double duration, double start) {
  Profile p = linear(from, to, duration, start);
  p.kind_ = Kind::kSmooth;
  return p;
}

Profile Profile::sinusoidal(double mean, double amplitude, double frequency_hz, double phase_rad,
                            double start) {
  if (!(frequency_hz >= 0.0 && std::isfinite(frequency_hz)))
    throw SpecError("", "a sinusoid's frequency must be finite and not negative");
  Profile p;
  p.kind_ = Kind::kSinusoidal;
  p.a_ = mean;
  p.b_ = amplitude;
  p.freq_ = frequency_hz;
  p.phase_ = phase_rad;
  p.start_ = start;
  return p;
}

Profile Profile::table(std::vector<double> times, std::vector<double> values) {
  if (times.size() != values.size() || times.size() < 2)
    throw SpecError("", "a table needs at least two (time, value) rows");
  for (size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1])) throw SpecError("", "table times must be strictly increasing");
  Profile p;
  p.kind_ = Kind::kTable;
  p.t_ = std::move(times);
  p.y_ = std::move(values);
  // Clamped cubic spline (first derivative zero at both ends): solve the tridiagonal system
  // for the knot second derivatives m_i (Thomas algorithm).
  const size_t n = p.t_.size();
  std::vector<double> lower(n, 0.0), diag(n, 0.0), upper(n, 0.0), rhs(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) {
      const double h = p.t_[i] - p.t_[i - 1];
      lower[i] = h / 6.0;
      diag[i] += h / 3.0;
      rhs[i] += (p.y_[i] - p.y_[i - 1]) / h;
    }
    if (i + 1 < n) {
      const double h = p.t_[i + 1] - p.t_[i];
      upper[i] = h / 6.0;
      diag[i] += h / 3.0;
      rhs[i] -= (p.y_[i + 1] - p.y_[i]) / h;
    }
  }
  // Signs: the clamped conditions give  sum h/6 m + h/3 m = +/- slope terms; rhs as built is
  // (slope_left - slope_right), so the system is A m = -rhs.
  for (auto& r : rhs) r = -r;
  for (size_t i = 1; i < n; ++i) {
    const double w = lower[i] / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  p.m_.assign(n, 0.0);
  p.m_[n - 1] = rhs[n - 1] / diag[n - 1];
  for (size_t i = n - 1; i-- > 0;) p.m_[i] = (rhs[i] - upper[i] * p.m_[i + 1]) / diag[i];
  return p;
}

ProfileSample Profile::ramp(double t, bool left_limit) const {
  ProfileSample s;
  // Compare with the breakpoint times themselves (with a rounding tolerance): an integrator
  // landing on a breakpoint may be an ulp away from it.
  const double end = start_ + duration_, eps = breakpointTolerance(end);
  const double tau = std::clamp((t - start_) / duration_, 0.0, 1.0);
  if (left_limit ? t <= start_ + eps : t < start_ - eps) {  // held before the start
    s.value = a_;
    return s;
  }
  if (left_limit ? t > end + eps : t >= end - eps) {  // held after the end
    s.value = b_;
    return s;
  }
  if (kind_ == Kind::kLinear) {
    s.value = a_ + (b_ - a_) * tau;
    s.rate = (b_ - a_) / duration_;
  } else if (kind_ == Kind::kExponential) {
    const double c = std::log(b_ / a_) / duration_;
    s.value = a_ * std::exp(c * (t - start_));
    s.rate = c * s.value;
    s.accel = c * s.rate;
  } else {
    const double tau2 = tau * tau;
    const double shape = tau2 * tau * (10.0 - 15.0 * tau + 6.0 * tau2);
    const double dshape = 30.0 * tau2 * (1.0 - 2.0 * tau + tau2);
    const double ddshape = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2);
    s.value = a_ + (b_ - a_) * shape;
    s.rate = (b_ - a_) * dshape / duration_;
    s.accel = (b_ - a_) * ddshape / (duration_ * duration_);
  }
  return s;
}

ProfileSample Profile::spline(double t, bool left_limit) const {
  ProfileSample s;
  if (left_limit ? t <= t_.front() : t < t_.front()) {
    s.value = y_.front();
    return s;
  }
  if (left_limit ? t > t_.back() : t >= t_.back()) {
    s.value = y_.back();
    return s;
  }
  // Segment [t_i, t_i+1] holding t. From the left at the last knot (t == t_.back()) that is
  // the last segment, not one past it.
  const size_t last_segment = t_.size() - 2;
  const size_t i =
      std::min(last_segment,
               static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1);
  const double h = t_[i + 1] - t_[i];
  const double A = (t_[i + 1] - t) / h, B = (t - t_[i]) / h;
  s.value = A * y_[i] + B * y_[i + 1] +
            ((A * A * A - A) * m_[i] + (B * B * B - B) * m_[i + 1]) * h * h / 6.0;
  s.rate = (y_[i + 1] - y_[i]) / h - (3.0 * A * A - 1.0) / 6.0 * h * m_[i] +
           (3.0 * B * B - 1.0) / 6.0 * h * m_[i + 1];
  s.accel = A * m_[i] + B * m_[i + 1];
  return s;
}

ProfileSample Profile::pausedSample() const {
  ProfileSample s;
  s.value = sample(paused_at_, ProfileSide::kAfter).value;
  return s;
}

Profile Profile::pausedAt(double t) const {
  Profile p = *this;
  if (paused_) return p;
  p.paused_ = true;
  p.paused_at_ = t - delay_;
  return p;
}

Profile Profile::resumedAt(double t) const {
  Profile p = *this;
  if (!paused_) return p;
  p.paused_ = false;
  p.delay_ = t - paused_at_;
  return p;
}

ProfileSample Profile::sample(double t, ProfileSide side) const {
  const bool left_limit = side == ProfileSide::kBefore;
  ProfileSample s;
  switch (kind_) {
    case Kind::kConstant:
      s.value = a_;
      return s;
    case Kind::kLinear:
    case Kind::kExponential:
    case Kind::kSmooth:
      return ramp(t, left_limit);
    case Kind::kSinusoidal: {
      const double w = 2.0 * kPi * freq_;
      const double arg = w * (t - start_) + phase_;
      s.value = a_ + b_ * std::sin(arg);
      s.rate = b_ * w * std::cos(arg);
      s.accel = -b_ * w * w * std::sin(arg);
      return s;
    }
    case Kind::kTable:
      return spline(t, left_limit);
  }
  return s;
}

double Profile::rateJump(double t) const {
  if (paused_ || (kind_ != Kind::kLinear && kind_ != Kind::kExponential)) return 0.0;
  t -= delay_;
  const double end = start_ + duration_;
  const double scale = breakpointTolerance(end);
  if (std::abs(t - start_) <= scale) return sample(start_, ProfileSide::kAfter).rate;
  if (std::abs(t - end) <= scale) return -sample(end, ProfileSide::kBefore).rate;
  return 0.0;
}

std::vector<double> Profile::breakpoints() const {
  if (paused_) return {};
  switch (kind_) {
    case Kind::kLinear:
    case Kind::kExponential:
    case Kind::kSmooth:
      return {start_ + delay_, start_ + duration_ + delay_};
    case Kind::kTable:
      return {t_.front() + delay_, t_.back() + delay_};
    default:
      return {};
  }
}

std::pair<double, double> Profile::sampledRange() const {
  // A table's spline can overshoot its knots: sample every interval densely.
  double lo = y_.front(), hi = y_.front();
  for (size_t i = 0; i + 1 < t_.size(); ++i)
    for (int k = 0; k <= 64; ++k) {
      const double v = sample(t_[i] + (t_[i + 1] - t_[i]) * k / 64.0, ProfileSide::kAfter).value;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return {lo, hi};
}

double Profile::minValue() const {
  switch (kind_) {
    case Kind::kConstant:
      return a_;
    case Kind::kSinusoidal:
      return a_ - std::abs(b_);
    case Kind::kTable:
      return sampledRange().first;
    default:
      return std::min(a_, b_);
  }
}

double Profile::maxValue() const {
  switch (kind_) {
    case Kind::kConstant:
      return a_;
    case Kind::kSinusoidal:
      return a_ + std::abs(b_);
    case Kind::kTable:
      return sampledRange().second;
    default:
      return std::max(a_, b_);
  }
}

VectorProfile VectorProfile::constant(const Vec3& v) {
  VectorProfile p;
  p.x = Profile::constant(v.x());
  p.y = Profile::constant(v.y());
  p.z = Profile::constant(v.z());
  return p;
}

void VectorProfile::evaluate(double t, Vec3& value, Vec3& rate, Vec3& accel,
                             ProfileSide side) const {
  const ProfileSample sx = x(t, side), sy = y(t, side), sz = z(t, side);
  value << sx.value, sy.value, sz.value;
  rate << sx.rate, sy.rate, sz.rate;
  accel << sx.accel, sy.accel, sz.accel;
}

std::vector<double> VectorProfile::breakpoints() const {
  std::vector<double> all = x.breakpoints();
  for (double b : y.breakpoints()) all.push_back(b);
  for (double b : z.breakpoints()) all.push_back(b);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

}  // namespace tethys
