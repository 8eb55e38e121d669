#include "engrais/navigation/control_inputs.hpp"

#include <algorithm>
#include <cmath>

namespace engrais::navigation {

namespace {

double extent(const geometry::Line& l, double min_extent) {
  const double e = std::abs(l.x_max - l.x_min);
  return std::isfinite(e) ? std::max(e, min_extent) : min_extent;
}

double samples(const geometry::Line& l) {
  return static_cast<double>(std::max<std::size_t>(l.support, 1));
}

}  // namespace

double slope_weight(const geometry::Line& l, double min_extent) {
  const double e = extent(l, min_extent);
  return samples(l) * e * e;
}

double offset_weight(const geometry::Line& l, double min_extent) {
  const double e = extent(l, min_extent);
  const double xc = 0.5 * (l.x_min + l.x_max);
  const double lever = std::isfinite(xc) ? xc / e : 0.0;
  return samples(l) / (1.0 + 12.0 * lever * lever);
}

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

double offset_with_slope(const geometry::Line& l, double slope) {
  if (!std::isfinite(slope) || !std::isfinite(l.x_min) || !std::isfinite(l.x_max) ||
      !(l.x_max > l.x_min))
    return l.perpendicular_offset();
  if (l.x_min <= 0.0 && l.x_max >= 0.0) return l.perpendicular_offset();
  // A least-squares line's error pivots about its segment's centre: the best-known point.
  const double x = 0.5 * (l.x_min + l.x_max);
  return (l.slope * x + l.intercept - slope * x) / std::sqrt(slope * slope + 1.0);
}

double implied_lane_centre(const Selection& sel, std::size_t slot) {
  const double place =
      (static_cast<double>(sel.lines.size()) / 2.0 - 0.5 - static_cast<double>(slot)) *
      sel.row_spacing;
  const auto angle = field_angle(sel);
  const double slope = angle ? std::tan(*angle) : sel.lines[slot].line.slope;
  return offset_with_slope(sel.lines[slot].line, slope) - place;
}

std::optional<double> lane_centre(const Selection& sel) {
  if (!(sel.row_spacing > 0.0)) return std::nullopt;
  double sum = 0.0, weight = 0.0;
  for (std::size_t i = 0; i < sel.lines.size(); ++i) {
    const auto& s = sel.lines[i];
    if (!s.found) continue;
    // A corrupt row makes the whole selection suspect: no centre, so the robot holds still.
    if (!std::isfinite(s.line.intercept) || !std::isfinite(s.line.slope)) return std::nullopt;
    const double w = offset_weight(s.line);
    sum += w * implied_lane_centre(sel, i);
    weight += w;
  }
  if (!(weight > 0.0)) return std::nullopt;
  return sum / weight;
}

double lane_information(const Selection& sel) {
  double weight = 0.0;
  for (const auto& s : sel.lines)
    if (s.found) weight += offset_weight(s.line);
  return weight;
}

double angle_information(const Selection& sel) {
  double weight = 0.0;
  for (const auto& s : sel.lines)
    if (s.found && std::isfinite(s.line.slope)) weight += slope_weight(s.line);
  return weight;
}

std::optional<double> field_angle(const Selection& sel) {
  double sum = 0.0, weight = 0.0;
  for (const auto& s : sel.lines) {
    if (!s.found || !std::isfinite(s.line.slope)) continue;
    const double w = slope_weight(s.line);
    sum += w * std::atan(s.line.slope);
    weight += w;
  }
  if (!(weight > 0.0)) return std::nullopt;
  return sum / weight;
}

std::optional<ControlInputs> compute_control_inputs(const Selection& sel) {
  if (sel.lines.size() < 2 || !sel.has_found()) return std::nullopt;
  const auto angle = field_angle(sel);
  if (!angle) return std::nullopt;
  if (const auto c = lane_centre(sel)) {
    const double half_d = 0.5 * sel.row_spacing;
    const auto ratio = lane_ratio(half_d + *c, half_d - *c);
    if (!ratio) return std::nullopt;
    return ControlInputs{*ratio, *angle};
  }
  const std::size_t half = sel.lines.size() / 2;
  const auto& l = sel.lines[half - 1];
  const auto& r = sel.lines[half];
  if (!(l.found || l.line.predicted) || !(r.found || r.line.predicted)) return std::nullopt;
  const auto ratio = lane_ratio(l.line.perpendicular_offset(), -r.line.perpendicular_offset());
  if (!ratio) return std::nullopt;
  return ControlInputs{*ratio, *angle};
}

}  // namespace engrais::navigation
