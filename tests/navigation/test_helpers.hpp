// Synthetic robot-frame rows for the navigation unit tests.
#pragma once

#include <cmath>
#include <string>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/control_inputs.hpp"
#include "engrais/navigation/types.hpp"

namespace navtest {

namespace geo = engrais::geometry;
namespace nav = engrais::navigation;

inline const std::string kFll =
    std::string(ENGRAIS_LAUNCH_CFG_DIR) + "/fuzzy/engrais_controller.fll";

inline geo::Line line(double slope, double intercept, double x_min = -3.0, double x_max = 3.0,
                      std::size_t support = 10) {
  geo::Line l;
  l.slope = slope;
  l.intercept = intercept;
  l.x_min = x_min;
  l.x_max = x_max;
  l.support = support;
  return l;
}

// Rows of a lane of spacing d seen by a robot `lateral` m left of the lane centre and with the
// rows at `angle` rad in its frame: slot i has perpendicular offset (n/2 - 0.5 - i) d - lateral.
inline geo::LineList rows(double d, double lateral = 0.0, double angle = 0.0, double x_min = -3.0,
                          double x_max = 3.0, int n = 4) {
  geo::LineList out;
  const double a = std::tan(angle);
  for (int i = 0; i < n; ++i) {
    const double p = (n / 2.0 - 0.5 - i) * d - lateral;
    out.push_back(line(a, p * std::sqrt(a * a + 1.0), x_min, x_max));
  }
  return out;
}

// A tracking selection holding `lines`, all found, with the lane estimate they measure (as the
// row tracker would give after a few periods: a centimetre of uncertainty).
inline nav::Selection selection(const geo::LineList& lines, double d) {
  nav::Selection s;
  for (const auto& l : lines) s.lines.push_back({l, true});
  s.row_spacing = d;
  s.status = nav::TrackStatus::Tracking;
  s.found_count = lines.size();
  const auto centre = nav::lane_centre(s);
  const auto angle = nav::field_angle(s);
  if (centre && angle) s.estimate = {true, *centre, *angle, 0.01, 0.01, 0.0, 0.0};
  return s;
}

}  // namespace navtest
