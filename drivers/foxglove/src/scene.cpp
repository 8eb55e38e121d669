#include "engrais/foxglove/scene.hpp"

#include <json/json.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engrais/components/navigation_values.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::foxglove {

namespace {

Json::Value vec3(double x, double y, double z) {
  Json::Value v;
  v["x"] = x;
  v["y"] = y;
  v["z"] = z;
  return v;
}

Json::Value pose(double x, double y, double z, double yaw = 0.0) {
  Json::Value p;
  p["position"] = vec3(x, y, z);
  Json::Value q;
  q["x"] = 0.0;
  q["y"] = 0.0;
  q["z"] = std::sin(yaw / 2);
  q["w"] = std::cos(yaw / 2);
  p["orientation"] = q;
  return p;
}

Json::Value color(double r, double g, double b, double a = 1.0) {
  Json::Value c;
  c["r"] = r;
  c["g"] = g;
  c["b"] = b;
  c["a"] = a;
  return c;
}

// An entity with every primitive list present (Foxglove's JSON decoder expects them).
Json::Value entity(const std_msgs::msg::Header& header, const std::string& id) {
  Json::Value e;
  Json::Value stamp;
  stamp["sec"] = header.stamp().sec();
  stamp["nsec"] = header.stamp().nanosec();
  e["timestamp"] = stamp;
  e["frame_id"] = header.frame_id();
  e["id"] = id;
  Json::Value zero;
  zero["sec"] = 0;
  zero["nsec"] = 0;
  e["lifetime"] = zero;  // until replaced by the next message on the topic
  e["frame_locked"] = true;
  for (const char* list : {"metadata", "arrows", "cubes", "spheres", "cylinders", "lines",
                           "triangles", "texts", "models"})
    e[list] = Json::Value(Json::arrayValue);
  return e;
}

Json::Value line_strip(const std::vector<std::pair<double, double>>& points, const Json::Value& c,
                       double thickness) {
  Json::Value l;
  l["type"] = 0;  // LINE_STRIP
  l["pose"] = pose(0, 0, 0);
  l["thickness"] = thickness;
  l["scale_invariant"] = false;
  l["points"] = Json::Value(Json::arrayValue);
  for (const auto& [x, y] : points) l["points"].append(vec3(x, y, 0.02));
  l["color"] = c;
  l["colors"] = Json::Value(Json::arrayValue);
  l["indices"] = Json::Value(Json::arrayValue);
  return l;
}

Json::Value row_line(const engrais_msgs::msg::LineModel& line, const Json::Value& c,
                     double thickness) {
  const double x0 = line.x_min(), x1 = line.x_max();
  return line_strip(
      {{x0, line.slope() * x0 + line.intercept()}, {x1, line.slope() * x1 + line.intercept()}}, c,
      thickness);
}

void add_points(Json::Value& e, const std::vector<engrais_msgs::msg::Point2D>& points,
                const Json::Value& c, double size) {
  for (const auto& p : points) {
    Json::Value s;
    s["pose"] = pose(p.x(), p.y(), 0.02);
    s["size"] = vec3(size, size, size);
    s["color"] = c;
    e["spheres"].append(s);
  }
}

Json::Value text(const std::string& t, double x, double y, const Json::Value& c) {
  Json::Value v;
  v["pose"] = pose(x, y, 0.6);
  v["billboard"] = true;
  v["font_size"] = 14.0;
  v["scale_invariant"] = true;
  v["color"] = c;
  v["text"] = t;
  return v;
}

std::vector<Json::Value> point_set(const void* m, const std::string& topic, const RobotShape&) {
  const auto& set = *static_cast<const engrais_msgs::msg::PointSet*>(m);
  Json::Value e = entity(set.header(), topic + "/points");
  add_points(e, set.points(), color(0.9, 0.9, 0.9, 0.9), 0.03);
  return {e};
}

std::vector<Json::Value> line_set(const void* m, const std::string& topic, const RobotShape&) {
  const auto& set = *static_cast<const engrais_msgs::msg::LineSet*>(m);
  Json::Value e = entity(set.header(), topic + "/lines");
  for (const auto& line : set.lines())
    e["lines"].append(row_line(line, color(0.2, 0.6, 1.0), 0.02));
  return {e};
}

std::vector<Json::Value> row_selection(const void* m, const std::string& topic, const RobotShape&) {
  const auto& s = *static_cast<const engrais_msgs::msg::RowSelection*>(m);
  Json::Value rows = entity(s.header(), topic + "/rows");
  // Found rows green, predicted rows yellow (the colours the original tool drew them in, so that
  // its users read the view at once); held-over rows grey.
  for (const auto& slot : s.lines()) {
    const Json::Value c = slot.found()              ? color(0.1, 0.85, 0.2)
                          : slot.line().predicted() ? color(1.0, 0.85, 0.0)
                                                    : color(0.5, 0.5, 0.5, 0.6);
    rows["lines"].append(row_line(slot.line(), c, 0.05));
  }
  rows["texts"].append(text(components::track_status_name(s.status()) + std::string(", spacing ") +
                                std::to_string(s.row_spacing()).substr(0, 5) + " m, " +
                                std::to_string(s.found_count()) + " found",
                            -1.0, 0.0, color(1, 1, 1)));
  Json::Value points = entity(s.header(), topic + "/fused_points");
  add_points(points, s.points(), color(1.0, 0.4, 0.1, 0.9), 0.04);
  return {rows, points};
}

std::vector<Json::Value> nav_state(const void* m, const std::string& topic,
                                   const RobotShape& robot) {
  const auto& s = *static_cast<const engrais_msgs::msg::NavState*>(m);
  // The lane the FSM follows: its two rows and the centre line between them.
  Json::Value lane = entity(s.header(), topic + "/lane");
  for (const auto& line : s.selected())
    lane["lines"].append(row_line(line, color(0.3, 0.5, 1.0, 0.8), 0.03));
  if (s.selected().size() == 2) {
    const auto& a = s.selected()[0];
    const auto& b = s.selected()[1];
    const double x0 = std::max(a.x_min(), b.x_min()), x1 = std::min(a.x_max(), b.x_max());
    auto mid = [&](double x) {
      return 0.5 * (a.slope() * x + a.intercept() + b.slope() * x + b.intercept());
    };
    if (x1 > x0)
      lane["lines"].append(line_strip({{x0, mid(x0)}, {x1, mid(x1)}}, color(0.3, 0.5, 1.0), 0.02));
  }
  char summary[160];
  std::snprintf(summary, sizeof summary, "lane %u  ratio %+.2f  angle %+.1f deg", s.lane_index(),
                s.ratio(), s.angle() * 180.0 / M_PI);
  lane["texts"].append(
      text(components::nav_state_name(s.state()) + (s.reason().empty() ? "" : ": " + s.reason()),
           0.0, 0.0, color(1, 1, 1)));
  lane["texts"].append(text(summary, 0.0, -0.3, color(0.8, 0.8, 1.0)));

  Json::Value body = entity(s.header(), topic + "/robot");
  const double l = robot.length / 2, w = robot.width / 2;
  body["lines"].append(
      line_strip({{l, w}, {-l, w}, {-l, -w}, {l, -w}, {l, w}}, color(0.95, 0.95, 0.95), 0.02));
  body["arrows"].append([&] {
    Json::Value a;
    a["pose"] = pose(0, 0, 0.05);
    a["shaft_length"] = l;
    a["shaft_diameter"] = 0.03;
    a["head_length"] = 0.12;
    a["head_diameter"] = 0.08;
    a["color"] = color(0.95, 0.95, 0.95);
    return a;
  }());
  for (double side : {1.0, -1.0}) {
    Json::Value wheel;
    wheel["pose"] = pose(0, side * robot.track / 2, robot.wheel_radius);
    wheel["pose"]["orientation"] = [] {  // the cylinder's axis along y
      Json::Value q;
      q["x"] = std::sqrt(0.5);
      q["y"] = 0.0;
      q["z"] = 0.0;
      q["w"] = std::sqrt(0.5);
      return q;
    }();
    wheel["size"] = vec3(2 * robot.wheel_radius, 2 * robot.wheel_radius, robot.wheel_width);
    wheel["bottom_scale"] = 1.0;
    wheel["top_scale"] = 1.0;
    wheel["color"] = color(0.2, 0.2, 0.2, 0.9);
    body["cylinders"].append(wheel);
  }
  return {lane, body};
}

}  // namespace

const std::map<std::string_view, EntityMaker>& scene_makers() {
  static const std::map<std::string_view, EntityMaker> makers = {
      {"engrais_msgs/msg/PointSet", point_set},
      {"engrais_msgs/msg/LineSet", line_set},
      {"engrais_msgs/msg/RowSelection", row_selection},
      {"engrais_msgs/msg/NavState", nav_state},
  };
  return makers;
}

std::string scene_update(const std::vector<Json::Value>& entities) {
  Json::Value update;
  update["deletions"] = Json::Value(Json::arrayValue);
  update["entities"] = Json::Value(Json::arrayValue);
  for (const auto& e : entities) update["entities"].append(e);
  Json::StreamWriterBuilder w;
  w["indentation"] = "";
  return Json::writeString(w, update);
}

const std::string& scene_update_json_schema() {
  static const std::string schema =
      R"({"title":"foxglove.SceneUpdate","description":"An update to the entities displayed in a 3D scene","type":"object",)"
      R"("properties":{"deletions":{"type":"array","items":{"type":"object"}},)"
      R"("entities":{"type":"array","items":{"type":"object"}}}})";
  return schema;
}

}  // namespace engrais::foxglove
