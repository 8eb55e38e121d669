// Conversions between message types and the algorithm libraries' plain types, shared by the
// components so that each adapter stays a few lines long.
#pragma once

#include <vector>

#include "engrais/composition/clock.hpp"
#include "engrais/geometry/types.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::components {

inline geometry::PointSet to_points(const std::vector<engrais_msgs::msg::Point2D>& points) {
  geometry::PointSet out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back({p.x(), p.y(), p.weight()});
  return out;
}

inline geometry::PointSet to_points(const engrais_msgs::msg::PointSet& message) {
  return to_points(message.points());
}

inline void to_message(const geometry::PointSet& points,
                       std::vector<engrais_msgs::msg::Point2D>& out) {
  out.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i].x(points[i].x);
    out[i].y(points[i].y);
    out[i].weight(points[i].weight);
  }
}

inline void to_message(const geometry::PointSet& points, engrais_msgs::msg::PointSet& message) {
  to_message(points, message.points());
}

inline engrais_msgs::msg::LineModel to_message(const geometry::Line& line) {
  engrais_msgs::msg::LineModel m;
  m.slope(line.slope);
  m.intercept(line.intercept);
  m.x_min(line.x_min);
  m.x_max(line.x_max);
  m.support(static_cast<std::uint32_t>(line.support));
  m.energy(line.energy);
  m.predicted(line.predicted);
  return m;
}

inline geometry::Line to_line(const engrais_msgs::msg::LineModel& m) {
  geometry::Line line;
  line.slope = m.slope();
  line.intercept = m.intercept();
  line.x_min = m.x_min();
  line.x_max = m.x_max();
  line.support = m.support();
  line.energy = m.energy();
  line.predicted = m.predicted();
  return line;
}

inline geometry::LineList to_lines(const engrais_msgs::msg::LineSet& message) {
  geometry::LineList lines;
  lines.reserve(message.lines().size());
  for (const auto& m : message.lines()) lines.push_back(to_line(m));
  return lines;
}

inline std_msgs::msg::Header make_header(composition::Time stamp, const std::string& frame_id) {
  std_msgs::msg::Header header;
  header.stamp(composition::to_stamp(stamp));
  header.frame_id(frame_id);
  return header;
}

}  // namespace engrais::components
