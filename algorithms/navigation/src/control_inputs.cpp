#include "engrais/navigation/control_inputs.hpp"

#include <algorithm>
#include <cmath>

namespace engrais::navigation {

std::optional<double> lane_ratio(double left, double right) {
  if (!std::isfinite(left) || !std::isfinite(right)) return std::nullopt;
  if (left <= 0.0 && right <= 0.0) return std::nullopt;
  if (left <= 0.0) return -1.0;
  if (right <= 0.0) return 1.0;
  // Same shape as the original (L/R - 1 or 1 - R/L) but on signed distances, so it never
  // divides by zero and a row on the wrong side cannot look centred.
  const double r = left <= right ? left / right - 1.0 : 1.0 - right / left;
  return std::clamp(r, -1.0, 1.0);
}

std::optional<double> field_angle(const Selection& sel) {
  double sum = 0.0, weight = 0.0;
  for (const auto& s : sel.lines) {
    if (!s.found || !std::isfinite(s.line.slope)) continue;
    const double w = static_cast<double>(std::max<std::size_t>(s.line.support, 1));
    sum += w * std::atan(s.line.slope);
    weight += w;
  }
  if (weight <= 0.0) return std::nullopt;
  return sum / weight;
}

std::optional<ControlInputs> compute_control_inputs(const Selection& sel) {
  if (sel.lines.size() < 2 || !sel.has_found()) return std::nullopt;
  const auto angle = field_angle(sel);
  if (!angle) return std::nullopt;
  const std::size_t half = sel.lines.size() / 2;
  const auto& l = sel.lines[half - 1];
  const auto& r = sel.lines[half];
  if (!(l.found || l.line.predicted) || !(r.found || r.line.predicted)) return std::nullopt;
  const auto ratio = lane_ratio(l.line.perpendicular_offset(), -r.line.perpendicular_offset());
  if (!ratio) return std::nullopt;
  return ControlInputs{*ratio, *angle};
}

}  // namespace engrais::navigation
