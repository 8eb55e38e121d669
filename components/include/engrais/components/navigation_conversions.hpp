// Conversions between the navigation stages' messages (RowSelection, ControlInputs) and the
// navigation library's types, shared by the row selector and the FSM components.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "engrais/components/conversions.hpp"
#include "engrais/components/navigation_values.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::components {

// The selection's fields; the caller fills the header and the transport's own fields
// (lane_shifts, lidar_silence).
inline engrais_msgs::msg::RowSelection to_message(const navigation::Selection& sel,
                                                  const geometry::PointSet& points) {
  engrais_msgs::msg::RowSelection m;
  for (const auto& slot : sel.lines) {
    engrais_msgs::msg::SelectedLine s;
    s.line(to_message(slot.line));
    s.found(slot.found);
    m.lines().push_back(std::move(s));
  }
  m.row_spacing(sel.row_spacing);
  m.status(to_message(sel.status));
  m.found_count(static_cast<std::uint32_t>(sel.found_count));
  m.init_samples(static_cast<std::uint32_t>(sel.init_samples));
  m.missed_cycles(static_cast<std::uint32_t>(sel.missed_cycles));
  to_message(points, m.points());
  const navigation::LaneState& e = sel.estimate;
  auto& out = m.estimate();
  out.valid(e.valid);
  out.centre(e.centre);
  out.angle(e.angle);
  out.centre_sigma(e.centre_sigma);
  out.angle_sigma(e.angle_sigma);
  out.along(e.along);
  out.unobserved(e.unobserved);
  m.note(sel.note);
  m.init_heading(sel.init_heading);
  m.rejected_inputs(static_cast<std::uint32_t>(sel.rejected_inputs));
  m.lane_shifts(static_cast<std::int32_t>(sel.lane_index));
  return m;
}

// nullopt when the status is no navigation::TrackStatus.
inline std::optional<navigation::Selection> to_selection(const engrais_msgs::msg::RowSelection& m) {
  const auto status = track_status_of(m.status());
  if (!status) return std::nullopt;
  navigation::Selection sel;
  sel.lines.reserve(m.lines().size());
  for (const auto& s : m.lines()) sel.lines.push_back({to_line(s.line()), s.found()});
  sel.row_spacing = m.row_spacing();
  sel.status = *status;
  sel.found_count = m.found_count();
  sel.init_samples = m.init_samples();
  sel.missed_cycles = m.missed_cycles();
  const auto& e = m.estimate();
  sel.estimate = {e.valid(),       e.centre(), e.angle(),     e.centre_sigma(),
                  e.angle_sigma(), e.along(),  e.unobserved()};
  // An estimate that does not hold numbers is no estimate (a corrupt or hand-made message).
  if (!std::isfinite(e.centre()) || !std::isfinite(e.angle()) || !std::isfinite(e.centre_sigma()))
    sel.estimate.valid = false;
  sel.note = m.note();
  sel.init_heading = m.init_heading();
  sel.rejected_inputs = m.rejected_inputs();
  sel.lane_index = m.lane_shifts();
  return sel;
}

}  // namespace engrais::components
