#include "engrais/navigation/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace engrais::navigation {

Motion compose(const Motion& a, const Motion& b) {
  const double c = std::cos(a.dyaw), s = std::sin(a.dyaw);
  Motion m;
  m.dx = a.dx + c * b.dx - s * b.dy;
  m.dy = a.dy + s * b.dx + c * b.dy;
  m.dyaw = a.dyaw + b.dyaw;
  m.distance = a.distance + b.distance;
  m.valid = a.valid && b.valid;
  return m;
}

Motion arc_motion(double left, double right, double dt, double wheel_separation) {
  const double v = 0.5 * (left + right);
  const double w = (right - left) / wheel_separation;
  Motion step;
  step.valid = true;
  step.dyaw = w * dt;
  step.distance = std::abs(v) * dt;
  // Exact arc: the chord of length 2 (v / w) sin(w dt / 2) along the mean heading.
  const double half = 0.5 * step.dyaw;
  const double chord = std::abs(half) < 1e-9 ? v * dt : v * dt * std::sin(half) / half;
  step.dx = chord * std::cos(half);
  step.dy = chord * std::sin(half);
  return step;
}

WheelOdometry::WheelOdometry(OdometryParams params) : params_(params) {
  if (!(params_.wheel_separation > 0.0) || !std::isfinite(params_.wheel_separation))
    throw std::invalid_argument("odometry: wheel_separation must be positive (m)");
  if (!(params_.max_reading_age > 0.0) || !std::isfinite(params_.max_reading_age))
    throw std::invalid_argument("odometry: max_reading_age must be positive (s)");
}

void WheelOdometry::reset() {
  pending_.clear();
  now_.reset();
  speed_[0].reset();
  speed_[1].reset();
}

bool WheelOdometry::add(Wheel wheel, double stamp, double speed) {
  if (!std::isfinite(stamp) || !std::isfinite(speed)) return false;
  const Reading r{wheel, stamp, speed};
  // Keep stamp order; readings almost always come in order, so search from the back.
  auto it = pending_.end();
  while (it != pending_.begin() && std::prev(it)->stamp > stamp) --it;
  pending_.insert(it, r);
  return true;
}

void WheelOdometry::integrate(double until, Motion& m) {
  if (!now_ || !(until > *now_)) return;
  const double dt = until - *now_;
  const auto fresh = [&](int i) {
    return speed_[i].has_value() && until - stamp_[i] <= params_.max_reading_age;
  };
  if (!fresh(0) || !fresh(1)) {
    m.valid = false;
    now_ = until;
    return;
  }
  const Motion step = arc_motion(*speed_[0], *speed_[1], dt, params_.wheel_separation);
  const bool was_valid = m.valid;
  m = compose(m, step);
  m.valid = was_valid;
  now_ = until;
}

Motion WheelOdometry::advance_to(double time) {
  Motion m;
  m.valid = true;
  if (!std::isfinite(time)) {
    m.valid = false;
    return m;
  }
  while (!pending_.empty() && pending_.front().stamp <= time) {
    const Reading r = pending_.front();
    pending_.pop_front();
    if (!now_) now_ = r.stamp;
    integrate(std::max(r.stamp, *now_), m);
    const int i = static_cast<int>(r.wheel);
    speed_[i] = r.speed;
    stamp_[i] = std::max(r.stamp, *now_);
  }
  if (!now_) {
    m.valid = false;
    return m;
  }
  integrate(time, m);
  if (!speed_[0] || !speed_[1]) m.valid = false;
  return m;
}

}  // namespace engrais::navigation
