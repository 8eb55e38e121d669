// engrais-calibrate: estimates the lidars' mounts (yaw, lateral offset) from a drive along a lane,
// from an MCAP recording (engrais-sim --record, engrais-host --record) or live while the graph
// runs, prints them and writes them as a graph overlay for the navigation's row selector.
// Exits 0 with a calibration, 2 on bad input or when the drive gave too little information
// (too short, too few rows, turning the whole time), 1 when an output cannot be written.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <utility>

#include "engrais/components/mount_calibration.hpp"
#include "engrais/components/type_names.hpp"
#include "engrais/composition/error.hpp"
#include "engrais/composition/exit_code.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/experiments/graph_overlay.hpp"
#include "engrais/experiments/sim_run.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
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
  bool check_mounts = false;
  bool verbose = false;
};

// The calibration component, reading what the selector reads, with the selector's mounts.
composition::ComponentSpec calibration_component(const composition::ComponentSpec& selector,
                                                 const Options& o) {
  composition::ComponentSpec c;
  c.name = "mount_calibration";
  c.type = components::type_names::kMountCalibration;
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
  for (const char* port : {"front_lines", "back_lines", "left_status", "right_status"})
    c.remaps[port] = selector.topic_of(port);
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

// Counts the row selector's mount warnings as a reader of its log sees them; passes errors on.
class WarningCounter : public composition::LogSink {
 public:
  void write(composition::LogLevel level, composition::Time stamp, std::string_view source,
             std::string_view text) override {
    if (level == composition::LogLevel::kWarn && text.find("disagree") != std::string_view::npos)
      ++warnings;
    else if (level >= composition::LogLevel::kError)
      errors_.write(level, stamp, source, text);
  }
  std::size_t warnings = 0;

 private:
  composition::StderrSink errors_{composition::LogLevel::kError};
};

// The row selector's online mount check replayed over a recording: the graph's selector, with
// its parameters, fed the recorded line sets and wheel status at their recorded times.
int check_mounts(const Options& o, const composition::GraphSpec& graph,
                 const composition::ComponentSpec& selector) {
  composition::GraphSpec to_run;
  to_run.file = graph.file;
  to_run.name = "engrais-calibrate --check-mounts";
  to_run.clock = composition::ClockKind::kVirtual;
  composition::ComponentSpec c = selector;
  c.host.clear();
  recording::RecordReplayOptions replay;
  replay.replay = o.recording;
  for (const char* port : {"front_lines", "back_lines", "left_status", "right_status"}) {
    const std::string topic = selector.topic_of(port);
    replay.topics.push_back(topic);
    if (graph.topics.count(topic)) to_run.topics[topic] = graph.topics.at(topic);
  }
  const std::string check_topic = selector.topic_of("mount_check");
  if (graph.topics.count(check_topic)) to_run.topics[check_topic] = graph.topics.at(check_topic);
  to_run.components.push_back(c);
  composition::HostOptions options;
  auto counter = std::make_shared<WarningCounter>();
  options.log_sink = counter;
  options.clock = composition::ClockKind::kVirtual;
  composition::Host host(std::move(to_run), options);
  composition::Topic* topic = host.bus().find(check_topic);
  if (!topic)
    throw composition::GraphError(graph.file + ": the row selector '" + selector.name +
                                  "' publishes no mount check (mount_check: {enabled: false}?)");
  struct Summary {
    std::size_t periods = 0, exceeded = 0;
    double first_valid = -1, first_exceeded = -1, max_angle = 0, max_offset = 0;
    engrais_msgs::msg::MountCheck last;
  } sum;
  topic->add_subscriber([&sum](const std::shared_ptr<const void>& message) {
    const auto& m = *static_cast<const engrais_msgs::msg::MountCheck*>(message.get());
    const double t = composition::to_seconds(composition::from_stamp(m.header().stamp()));
    ++sum.periods;
    if (m.valid()) {
      if (sum.first_valid < 0) sum.first_valid = t;
      sum.max_angle = std::max(sum.max_angle, std::abs(m.angle()));
      sum.max_offset = std::max(sum.max_offset, std::abs(m.offset()));
    }
    if (m.exceeded()) {
      if (sum.first_exceeded < 0) sum.first_exceeded = t;
      ++sum.exceeded;
    }
    sum.last = m;
  });
  recording::RecordReplay feeding(host, composition::ClockKind::kVirtual, replay, counter);
  host.run();
  feeding.finish();
  if (sum.periods == 0) throw std::invalid_argument(o.recording.string() + ": nothing to check");
  std::printf("mount check over %s: %zu periods, %.1f s with shared rows\n", o.recording.c_str(),
              sum.periods, sum.last.observed());
  if (sum.first_valid < 0) {
    std::printf("never valid: too little driven along rows both lidars saw\n");
  } else {
    std::printf(
        "valid from %.2f s; largest |angle| %.4f rad, |offset| %.4f m; last angle %+.4f rad, "
        "offset %+.4f m (thresholds %.4f rad, %.4f m)\n",
        sum.first_valid, sum.max_angle, sum.max_offset, sum.last.angle(), sum.last.offset(),
        sum.last.angle_threshold(), sum.last.offset_threshold());
  }
  if (sum.first_exceeded < 0)
    std::printf("exceeded: never; warnings: %zu\n", counter->warnings);
  else
    std::printf("exceeded: %zu periods, first at %.2f s; warnings: %zu\n", sum.exceeded,
                sum.first_exceeded, counter->warnings);
  return 0;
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
    if (o.selector.empty() ? c.type == components::type_names::kRowSelector : c.name == o.selector)
      selector = &c;
  }
  if (!selector)
    throw composition::GraphError(graph_path.string() + ": " +
                                  (o.selector.empty()
                                       ? std::string("no engrais::RowSelector component")
                                       : "no component '" + o.selector + "'") +
                                  " to take the lidar mounts and topics from");
  if (o.check_mounts) {
    if (o.live || !o.overlay.empty() || !o.write_graph.empty())
      throw std::invalid_argument("--check-mounts replays a --recording; it writes no overlay");
    return check_mounts(o, graph, *selector);
  }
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
  app.add_flag("--check-mounts", o.check_mounts,
               "instead of calibrating, replay the row selector's online mount check over the "
               "recording: how far the lidars disagreed, when it was exceeded, how many "
               "warnings it wrote");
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
