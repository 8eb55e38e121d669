#include "engrais/obstacle/gate.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace engrais::obstacle {

void validate(const GateParams& p) {
  if (!(p.clear_time >= 0.0 && std::isfinite(p.clear_time)))
    throw std::invalid_argument("obstacle gate: clear_time must be >= 0 (s)");
  if (p.confirm < 1) throw std::invalid_argument("obstacle gate: confirm must be >= 1");
}

ObstacleGate::ObstacleGate(GateParams params) : params_(params) {
  validate(params_);
}

void ObstacleGate::observe(double time, int direction, const CorridorReport& report) {
  if (direction == 0 || !std::isfinite(time)) return;
  Side& s = side(direction);
  if (!report.blocked) {
    s.streak = 0;
    return;
  }
  if (++s.streak < params_.confirm) return;
  s.last_seen = time;
  s.last = report;
}

std::string ObstacleGate::hold(double time, int direction) const {
  if (direction == 0) return "";
  const Side& s = side(direction);
  if (!s.last_seen) return "";
  const double clear = time - *s.last_seen;
  if (clear >= params_.clear_time) return "";
  char text[200];
  std::snprintf(text, sizeof text,
                "obstacle %s: %s %.2f m from the robot, %.2f m %s; corridor clear for %.1f of "
                "%.1f s",
                direction > 0 ? "ahead" : "behind", s.last.what.c_str(), s.last.distance,
                std::abs(s.last.lateral), s.last.lateral >= 0.0 ? "left" : "right",
                std::max(clear, 0.0), params_.clear_time);
  return text;
}

}  // namespace engrais::obstacle
