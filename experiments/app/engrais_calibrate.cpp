// engrais-calibrate: estimates the lidars' mounts (yaw, lateral offset) from a drive along a lane,
// from an MCAP recording (engrais-sim --record, engrais-host --record) or live while the graph
// runs, prints them and writes them as a graph overlay for the navigation's row selector.
// Exits 0 with a calibration, 2 on bad input or when the drive gave too little information
// (too short, too few rows, turning the whole time), 1 when an output cannot be written.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>

#include "engrais/components/mount_calibration.hpp"
#include "engrais/composition/error.hpp"
#include "engrais/composition/exit_code.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/experiments/graph_overlay.hpp"
#include "engrais/experiments/sim_run.hpp"
#include "engrais/recording/mcap_error.hpp"
#include "engrais/recording/record_replay.hpp"

namespace {

using namespace engrais;

struct Options {
  std::filesystem::path recording;
  bool live = false;
  std::filesystem::path graph;
  std::vector<std::filesystem::path> apply;
  std::string selector;
  std::string host;
  double duration = 0;
  std::string anchor = "mean";
  double anchor_offset = 0;
  double min_distance = 8.0;
  std::filesystem::path overlay;
  std::filesystem::path write_graph;
  bool verbose = false;
};

std::string remap_or(const composition::ComponentSpec& c, const std::string& port,
                     const std::string& fallback) {
  const auto it = c.remaps.find(port);
  return it == c.remaps.end() ? fallback : it->second;
}

// The calibration component, reading what the selector reads, with the selector's mounts.
composition::ComponentSpec calibration_component(const composition::ComponentSpec& selector,
                                                 const Options& o) {
  composition::ComponentSpec c;
  c.name = "mount_calibration";
  c.type = "engrais::MountCalibration";
  c.host = selector.host;
  c.origin = "engrais-calibrate";
  c.parameters = YAML::Node(YAML::NodeType::Map);
  if (selector.parameters["lidars"])
    c.parameters["lidars"] = YAML::Clone(selector.parameters["lidars"]);
  if (selector.parameters["wheel_separation"])
    c.parameters["wheel_separation"] = YAML::Clone(selector.parameters["wheel_separation"]);
  c.parameters["anchor"] = o.anchor;
  c.parameters["anchor_offset"] = o.anchor_offset;
  c.parameters["min_distance"] = o.min_distance;
  c.parameters["overlay_component"] = selector.name;
  c.remaps = {{"front_lines", remap_or(selector, "front_lines", "/front/lines")},
              {"back_lines", remap_or(selector, "back_lines", "/back/lines")},
              {"left_status", remap_or(selector, "left_status", "/wheels/left/status")},
              {"right_status", remap_or(selector, "right_status", "/wheels/right/status")}};
  return c;
}

void print_result(const calibration::CalibrationResult& r) {
  constexpr double deg = 180.0 / std::numbers::pi;
  std::printf(
      "drive: %.1f s, %.1f m driven, %.1f m along rows followed, %zu rows (%zu left, %zu "
      "right), %zu row tracks, %zu front/back pairs\n",
      r.duration, r.distance, r.along_distance, r.rows, r.rows_left, r.rows_right, r.tracks,
      r.pairs);
  if (!r.ok) return;
  std::printf(
      "front lidar: yaw %+.3f deg (sigma %.3f), lateral %+.1f mm -> mount (%.4f, %.4f, "
      "%.5f)\n",
      r.front.yaw * deg, r.front.yaw_sigma * deg, r.front.lateral * 1000.0, r.front_mount.x,
      r.front_mount.y, r.front_mount.yaw);
  std::printf(
      "back lidar:  yaw %+.3f deg (sigma %.3f), lateral %+.1f mm -> mount (%.4f, %.4f, "
      "%.5f)\n",
      r.back.yaw * deg, r.back.yaw_sigma * deg, r.back.lateral * 1000.0, r.back_mount.x,
      r.back_mount.y, r.back_mount.yaw);
  std::printf(
      "lateral offset difference front - back: %+.1f mm (sigma %.1f); the common part is "
      "anchored, not measured\n",
      r.offset_difference * 1000.0, r.offset_difference_sigma * 1000.0);
  std::printf("front/back residual after the fit: %.2f mrad, %.1f mm RMS\n",
              r.pair_angle_rms * 1000.0, r.pair_distance_rms * 1000.0);
}

int run(const Options& o) {
  if (o.recording.empty() == !o.live)
    throw std::invalid_argument("give either --recording FILE.mcap or --live");
  if (!o.live && (!o.host.empty() || o.duration > 0))
    throw std::invalid_argument("--host and --duration need --live");
  if (!o.host.empty() && !(o.duration > 0))
    throw std::invalid_argument("--live --host needs --duration (seconds to watch)");
  if (!std::isfinite(o.anchor_offset) || std::abs(o.anchor_offset) >= 1.0)
    throw std::invalid_argument("--anchor-offset: a finite offset in metres (|offset| < 1)");
  const std::filesystem::path graph_path =
      o.graph.empty() ? experiments::default_sim_graph() : o.graph;
  composition::GraphSpec graph = composition::load_graph(graph_path);
  for (const auto& overlay : o.apply) experiments::apply_overlay(graph, overlay);
  const composition::ComponentSpec* selector = nullptr;
  for (const auto& c : graph.components) {
    if (o.selector.empty() ? c.type == "engrais::RowSelector" : c.name == o.selector) selector = &c;
  }
  if (!selector)
    throw composition::GraphError(graph_path.string() + ": " +
                                  (o.selector.empty()
                                       ? std::string("no engrais::RowSelector component")
                                       : "no component '" + o.selector + "'") +
                                  " to take the lidar mounts and topics from");
  const composition::ComponentSpec calibrator = calibration_component(*selector, o);
  const std::string selector_name = selector->name;

  composition::HostOptions options;
  // Replayed into a graph of the calibration alone, every topic has a subscriber and no
  // publisher, which the host warns about; only errors are worth showing then.
  options.log_sink = std::make_shared<composition::StderrSink>(
      o.verbose ? composition::LogLevel::kInfo
                : (o.live ? composition::LogLevel::kWarn : composition::LogLevel::kError));
  composition::GraphSpec to_run;
  composition::ClockKind clock = composition::ClockKind::kVirtual;
  recording::RecordReplayOptions replay;
  if (o.live) {
    to_run = graph;
    to_run.components.push_back(calibrator);
    options.host = o.host;
    if (o.duration > 0) options.duration = composition::from_seconds(o.duration);
    clock = o.host.empty() ? graph.clock : composition::ClockKind::kSteady;
  } else {
    // Only the calibration, fed by the recording at its recorded times.
    to_run.file = graph.file;
    to_run.name = "engrais-calibrate";
    to_run.clock = composition::ClockKind::kVirtual;
    for (const auto& [port, topic] : calibrator.remaps) {
      replay.topics.push_back(topic);
      if (graph.topics.count(topic)) to_run.topics[topic] = graph.topics.at(topic);
    }
    composition::ComponentSpec c = calibrator;
    c.host.clear();
    to_run.components.push_back(c);
    replay.replay = o.recording;
    options.clock = composition::ClockKind::kVirtual;
  }
  composition::Host host(std::move(to_run), options);
  recording::RecordReplay feeding(host, clock, replay, options.log_sink);
  host.run();
  feeding.finish();
  const auto* component = dynamic_cast<const components::MountCalibrationComponent*>(
      host.find_component(calibrator.name));
  if (!component) throw std::runtime_error("the calibration component did not run on this host");
  const calibration::CalibrationResult& r = component->result();
  print_result(r);
  if (!r.ok) {
    std::cerr << "engrais-calibrate: no calibration: " << r.reason << "\n";
    return 2;
  }
  const std::string source =
      o.live ? "a live drive of " + graph_path.string() : o.recording.string();
  const std::string text = components::mount_overlay_text(r, selector_name, source);
  if (o.overlay.empty()) {
    std::cout << text;
  } else {
    std::ofstream out(o.overlay);
    out << text;
    if (!out) {
      std::cerr << "engrais-calibrate: cannot write the overlay '" << o.overlay.string() << "'\n";
      return 1;
    }
    std::printf("overlay: %s\n", std::filesystem::absolute(o.overlay).c_str());
  }
  if (!o.write_graph.empty()) {
    experiments::apply_overlay_text(graph, text, "the calibration");
    std::ofstream out(o.write_graph);
    out << "# " << graph_path.string() << " with the lidar mounts engrais-calibrate estimated from "
        << source << "\n"
        << composition::write_graph(graph);
    if (!out) {
      std::cerr << "engrais-calibrate: cannot write '" << o.write_graph.string() << "'\n";
      return 1;
    }
    std::printf("graph: %s\n", std::filesystem::absolute(o.write_graph).c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "engrais-calibrate: the lidars' mounts (yaw, lateral offset) from a drive along a lane, "
      "written as a graph overlay for the navigation's row selector"};
  Options o;
  app.add_option("--recording", o.recording,
                 "MCAP recording of the drive (engrais-sim --record, engrais-host --record) with "
                 "both lidars' line sets and both wheels' status")
      ->check(CLI::ExistingFile);
  app.add_flag("--live", o.live,
               "calibrate while the graph runs (the whole graph, or --host's share of it)");
  app.add_option("--graph", o.graph,
                 "the navigation's graph: its row selector gives the mounts believed and the "
                 "topics (default: launch_cfg/sim.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--apply", o.apply, "overlay applied to the graph first (repeatable)")
      ->check(CLI::ExistingFile);
  app.add_option("--selector", o.selector,
                 "the row selector's component name (default: the "
                 "graph's engrais::RowSelector)");
  app.add_option("--host", o.host, "with --live: run this host's share of a split graph");
  app.add_option("--duration", o.duration, "with --live: seconds to watch")
      ->check(CLI::PositiveNumber);
  app.add_option("--anchor", o.anchor,
                 "which lateral offset keeps the graph's value (rows cannot tell the offset "
                 "common to both lidars): mean (default), front or back")
      ->check(CLI::IsMember({"mean", "front", "back"}));
  app.add_option("--anchor-offset", o.anchor_offset,
                 "m: the anchored lateral offset's error, when measured (default 0)");
  app.add_option("--min-distance", o.min_distance,
                 "m driven along rows needed at least (default 8)")
      ->check(CLI::PositiveNumber);
  app.add_option("--overlay", o.overlay, "write the overlay here (default: standard output)");
  app.add_option("--write-graph", o.write_graph,
                 "also write the graph (with --apply overlays) with the calibration applied");
  app.add_flag("-v,--verbose", o.verbose, "log the graph's messages");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return composition::exit_code_of<recording::McapError, composition::GraphError>(
      "engrais-calibrate", [&] { return run(o); });
}
