#include "engrais/experiments/sim_run.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "engrais/components/type_names.hpp"
#include "engrais/composition/data_path.hpp"
#include "engrais/composition/error.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/drivers/simulation_type_names.hpp"
#include "engrais/experiments/graph_overlay.hpp"
#include "engrais/navigation/fsm.hpp"
#include "engrais/sim/run_record.hpp"
#include "engrais/sim/scripted_driver.hpp"

namespace engrais::experiments {

// The components this front end edits are found by type, through the names their libraries
// declare (type_names.hpp, simulation_type_names.hpp) and register under: a renamed type fails to
// compile here instead of silently leaving a graph unedited. The graph format stays as it is and
// composition knows no component: roles in the graph files would teach it what a simulation or a
// line finder is, and finding components by the ports they declare would guess from wiring.
namespace navigation_types = components::type_names;
namespace simulation_types = drivers::type_names;

std::filesystem::path default_sim_graph() {
  return composition::data_path("launch_cfg/sim.yaml");
}

geometry::Pose2 parse_pose(const std::string& text) {
  std::stringstream in(text);
  geometry::Pose2 pose;
  char c1 = 0, c2 = 0;
  if (!(in >> pose.x >> c1 >> pose.y >> c2 >> pose.yaw) || c1 != ',' || c2 != ',' || !in.eof()) {
    throw std::invalid_argument("start '" + text + "': expected X,Y,YAW (metres, metres, radians)");
  }
  return pose;
}

composition::GraphSpec compose_sim_graph(const SimRunRequest& r) {
  composition::GraphSpec graph =
      composition::load_graph(r.graph.empty() ? default_sim_graph() : r.graph);
  for (const auto& overlay : r.overlays) apply_overlay(graph, overlay);
  graph.seed = r.seed;
  if (r.max_time) {
    if (!(*r.max_time > 0)) throw std::invalid_argument("max-time must be positive seconds");
    try {
      graph.duration = composition::from_seconds(*r.max_time);
    } catch (const std::out_of_range& e) {
      throw std::invalid_argument(std::string("max-time: ") + e.what());
    }
  }
  if (r.lanes && *r.lanes < 1) throw std::invalid_argument("lanes must be at least 1");
  // The lanes a pattern visits, the start lane being 0: it drives lane 0 forward, and "left of
  // the direction of travel" is +y forward and -y backward.
  std::vector<double> pattern_lanes;
  if (!r.pattern.empty()) {
    if (r.lanes) throw std::invalid_argument("give either lanes or a pattern, not both");
    const std::vector<int> turns = navigation::parse_lane_pattern(r.pattern);
    long lane = 0;
    int motion = +1;
    pattern_lanes.push_back(0.0);
    for (std::size_t i = 0; i < turns.size(); ++i) {
      lane += turns[i] * motion;
      motion = -motion;
      if (lane < 0)
        throw std::invalid_argument("pattern '" + r.pattern + "': turn " + std::to_string(i + 1) +
                                    " leaves the field (lane " + std::to_string(lane) +
                                    "; the start lane is 0, the field's first toward -y)");
      pattern_lanes.push_back(static_cast<double>(lane));
    }
  }
  // A CSV path is made absolute so that the graph's fields_dir does not reinterpret it.
  std::string field = r.field;
  if (std::filesystem::exists(field)) field = std::filesystem::absolute(field).string();
  bool has_field = false, has_referee = false;
  for (auto& c : graph.components) {
    if (c.type == simulation_types::kSimulatedField) {
      has_field = true;
      c.parameters["field"] = field;
      if (!r.profile.empty()) c.parameters["profile"] = r.profile;
      if (r.start) {
        c.parameters["start"]["x"] = r.start->x;
        c.parameters["start"]["y"] = r.start->y;
        c.parameters["start"]["yaw"] = r.start->yaw;
      }
    } else if (c.type == simulation_types::kSimReferee) {
      has_referee = true;
      if (r.lanes) c.parameters["lanes"] = *r.lanes;
      if (!pattern_lanes.empty()) c.parameters["lanes_required"] = pattern_lanes;
      c.parameters["label"] =
          r.script.empty() ? r.algorithm : "scripted " + r.script.filename().string();
      if (!r.out_dir.empty())
        c.parameters["output_dir"] = std::filesystem::absolute(r.out_dir).string();
      if (!r.keep_history) c.parameters["keep_history"] = false;
    } else if (c.type == navigation_types::kFindlines) {
      c.parameters["algorithm"] = r.algorithm;
    } else if (c.type == navigation_types::kRowFsm && r.lanes) {
      c.parameters["fsm"]["lanes"] = *r.lanes;
    } else if (c.type == navigation_types::kRowFsm && !r.pattern.empty()) {
      c.parameters["fsm"]["pattern"] = r.pattern;
    }
  }
  if (!r.script.empty()) {
    // The script drives instead of the navigation: it takes the FSM's command topic, and the
    // selector and the fuzzy controller, which only serve the FSM, leave the graph.
    std::erase_if(graph.components, [](const composition::ComponentSpec& c) {
      return c.type == navigation_types::kRowSelector ||
             c.type == navigation_types::kFuzzyController;
    });
    for (auto& c : graph.components) {
      if (c.type != navigation_types::kRowFsm) continue;
      const auto topic = c.topic_of("wheel_command");
      const auto sim_driver =
          sim::ScriptedDriver::from_csv_file(r.script);  // validates before the run
      c.type = simulation_types::kScriptedDrive;
      c.parameters = YAML::Node(YAML::NodeType::Map);
      c.parameters["script"] = std::filesystem::absolute(r.script).string();
      c.parameters["end_after"] =
          sim_driver.commands().empty() ? 0.0 : sim_driver.commands().back().t;
      c.remaps = {{"wheel_command", topic}};
    }
  }
  if (!has_field)
    throw composition::GraphError(graph.file + ": the graph has no " +
                                  simulation_types::kSimulatedField + " component");
  if (!has_referee)
    throw composition::GraphError(graph.file + ": the graph has no " +
                                  simulation_types::kSimReferee + " component to score it");
  return graph;
}

SimRunResult run_simulation(const SimRunRequest& r) {
  composition::HostOptions options;
  options.clock = composition::ClockKind::kVirtual;
  options.log_sink = r.log_sink ? r.log_sink : std::make_shared<composition::MemorySink>();
  // The simulated field and its referee fill this record in (the field once it is built, the
  // referee once it has stopped): the run's results by type, whatever the components' names.
  const auto record = std::make_shared<sim::RunRecord>();
  options.services.provide(record);
  composition::GraphSpec graph = compose_sim_graph(r);
  if (r.extend_graph) r.extend_graph(graph);
  composition::Host host(std::move(graph), options);
  if (record->lane_count < 0)
    throw composition::GraphError(host.graph().file + ": the simulated field did not start");
  // More lanes than the field has would end as a plain failure after the whole run.
  if (r.lanes && *r.lanes > record->lane_count) {
    throw std::invalid_argument("lanes " + std::to_string(*r.lanes) + ": field '" +
                                record->field_name + "' has " + std::to_string(record->lane_count) +
                                " lanes");
  }
  SimRunResult result;
  if (r.before_run) r.before_run(host);
  result.exit_code = host.run();
  if (r.after_run) r.after_run(host);
  if (!record->scored)
    throw composition::GraphError(host.graph().file + ": the referee did not score the run");
  result.summary = std::move(record->summary);
  result.trajectory = std::move(record->trajectory);
  result.findlines_calls = std::move(record->findlines_calls);
  return result;
}

}  // namespace engrais::experiments
