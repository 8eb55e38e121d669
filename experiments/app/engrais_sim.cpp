// engrais-sim: drives the simulated robot through one field and writes its trajectory, plot and
// summary. Exits 0 when the run finished (whether or not the robot succeeded), 2 on bad input.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "engrais/composition/error.hpp"
#include "engrais/composition/exit_code.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/composition/logger.hpp"
#include "engrais/composition/pacer.hpp"
#include "engrais/experiments/sim_run.hpp"
#include "engrais/findlines/line_extractor.hpp"
#include "engrais/findlines/pcl_ransac.hpp"
#include "engrais/recording/mcap_error.hpp"
#include "engrais/recording/record_replay.hpp"
#include "engrais/sim/field.hpp"
#include "engrais/sim/profile.hpp"

int main(int argc, char** argv) {
  using namespace engrais;
  CLI::App app{
      "engrais-sim: drives the simulated robot through a field (virtual clock, as fast as the CPU "
      "allows)"};
  experiments::SimRunRequest request;
  std::string start;
  std::string graph;
  double max_time = 0;
  int lanes = 0;
  bool verbose = false;
  app.add_option("--field", request.field,
                 "engrais1|engrais2|engrais3|engrais4, a CSV of plants (x,y,kind,radius and "
                 "optionally row), generated:engraisN[:SEED] (a new field drawn with paper field "
                 "N's rule) or generated:family[:SEED] (one of the parametric field family)")
      ->capture_default_str();
  std::string algorithms;
  for (const auto name : findlines::algorithm_names())
    algorithms += (algorithms.empty() ? "" : "|") + std::string(name);
  app.add_option("--algorithm", request.algorithm,
                 algorithms + (findlines::pcl_ransac_available()
                                   ? ""
                                   : " (pcl-ransac: not in this build, it needs PCL)"))
      ->capture_default_str();
  app.add_option("--seed", request.seed, "seed of every random draw of the run")
      ->capture_default_str()
      // CLI11 would wrap -1 to 2^64 - 1 in silence.
      ->check(CLI::Validator(
          [](std::string& value) {
            return value.find('-') == std::string::npos ? std::string()
                                                        : "'" + value + "' is negative";
          },
          "SEED >= 0"));
  app.add_option("--profile", request.profile,
                 "simulated world: realistic (slip, command and odometry rounding and noise, "
                 "dropped lidar returns) or perfect (none); default: the graph's, realistic")
      ->check(CLI::IsMember(sim::profile_names()));
  app.add_option("--out", request.out_dir,
                 "folder for trajectory.csv, trajectory.svg, summary.json and field.csv (the "
                 "field's plants)")
      ->required();
  app.add_option("--lanes", lanes, "lanes to drive (default: the graph's, 5)")
      ->check(CLI::PositiveNumber);
  app.add_option("--pattern", request.pattern,
                 "lane pattern as the Field Robot Event writes it, e.g. S-2L-1R-F: after each row "
                 "end, enter the N-th lane left or right of the direction of travel");
  app.add_option("--start", start, "start pose X,Y,YAW in the field frame (default 0,0,0)");
  app.add_option("--max-time", max_time, "seconds of simulated time at most (default: the graph's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--graph", graph, "simulation graph (default: launch_cfg/sim.yaml)");
  app.add_option("--overlay", request.overlays,
                 "graph overlay applied to the graph (repeatable, in order): e.g. the lidar "
                 "mounts engrais-calibrate wrote, or the simulated lidars' mount_error")
      ->check(CLI::ExistingFile);
  app.add_option("--script", request.script,
                 "drive open loop from a CSV t,left,right (m/s) instead of the navigation")
      ->check(CLI::ExistingFile);
  app.add_flag("-v,--verbose", verbose, "log the graph's messages (state transitions, warnings)");
  recording::RecordReplayOptions record;
  app.add_option("--record", record.record,
                 "record the run's topics to this MCAP file (ROS 2 profile: ros2msg, cdr)");
  app.add_option("--topics", record.topics,
                 "with --record: only these topics (space or comma separated)")
      ->delimiter(',');
  double queue_report = 0;
  app.add_option("--queue-report", queue_report,
                 "log the graph's queues (executor deliveries and timers, DDS history depths) "
                 "every SECONDS of simulated time (shown with -v) and print them at the end")
      ->check(CLI::PositiveNumber);
  bool live = false;
  double rate = 1.0;
  int port = 8765;
  std::string address = "127.0.0.1";
  app.add_flag("--live", live,
               "serve the run to Foxglove (ws://ADDRESS:PORT) and pace the virtual clock to real "
               "time so a person can watch");
  app.add_option("--rate", rate, "with --live: simulated seconds per wall second")
      ->check(CLI::PositiveNumber);
  app.add_option("--port", port, "with --live: WebSocket port")->check(CLI::Range(0, 65535));
  app.add_option("--address", address,
                 "with --live: interface to listen on (0.0.0.0: every interface)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return composition::exit_code_of<recording::McapError, composition::GraphError, sim::FieldError>(
      "engrais-sim", [&] {
        bool known = false;
        for (auto name : findlines::algorithm_names()) known = known || name == request.algorithm;
        if (!known) {
          std::string names;
          for (auto name : findlines::algorithm_names())
            names += (names.empty() ? "" : ", ") + std::string(name);
          if (!findlines::pcl_ransac_available()) names += "; pcl-ransac needs a build with PCL";
          throw std::invalid_argument("unknown algorithm '" + request.algorithm +
                                      "' (known: " + names + ")");
        }
        if (request.out_dir.empty()) throw std::invalid_argument("--out: empty folder name");
        // Made now, so that an unwritable folder fails before the run rather than after it.
        std::error_code made;
        std::filesystem::create_directories(request.out_dir, made);
        if (made || !std::filesystem::is_directory(request.out_dir)) {
          throw std::invalid_argument("--out '" + request.out_dir.string() +
                                      "': cannot create the folder" +
                                      (made ? ": " + made.message() : std::string()));
        }
        if (!start.empty()) request.start = experiments::parse_pose(start);
        if (max_time > 0) request.max_time = max_time;
        if (lanes > 0) request.lanes = lanes;
        request.graph = graph;
        request.log_sink = std::make_shared<composition::StderrSink>(
            verbose ? composition::LogLevel::kInfo : composition::LogLevel::kWarn);
        if (!record.topics.empty() && record.record.empty())
          throw std::invalid_argument("--topics needs --record");
        if (!live && (app.count("--rate") || app.count("--port") || app.count("--address")))
          throw std::invalid_argument("--rate, --port and --address need --live");
        if (live) {
          request.extend_graph = [&](composition::GraphSpec& composed) {
            composition::ComponentSpec bridge;
            bridge.name = "foxglove";
            bridge.type = "engrais::FoxgloveBridge";
            bridge.origin = "engrais-sim --live";
            bridge.parameters["port"] = port;
            bridge.parameters["address"] = address;
            composed.components.push_back(bridge);
          };
          // The bridge says where it listens; keep that line even without -v.
          if (!verbose)
            request.log_sink =
                std::make_shared<composition::StderrSink>(composition::LogLevel::kInfo);
        }
        std::unique_ptr<recording::RecordReplay> recorder;
        std::uint64_t recorded_messages = 0, recorded_bytes = 0;
        std::size_t recorded_topics = 0;
        // engrais-sim writes what it keeps to its files as it goes, so a run of any length
        // holds the same memory (scripts/soak.sh).
        request.keep_history = false;
        std::optional<composition::Duration> queue_period;
        if (queue_report > 0) {
          try {
            queue_period = composition::from_seconds(queue_report);
          } catch (const std::out_of_range& e) {
            throw std::invalid_argument(std::string("--queue-report: ") + e.what());
          }
        }
        std::string final_queues;
        std::unique_ptr<composition::Logger> queue_log;
        request.before_run = [&](composition::Host& host) {
          if (queue_period) {
            queue_log = std::make_unique<composition::Logger>("queues", &host.executor().clock(),
                                                              request.log_sink);
            queue_log->info(host.queue_report());
            host.executor().add_timer(
                *queue_period, [&host, &queue_log] { queue_log->info(host.queue_report()); });
          }
          if (live) composition::pace_to_wall_clock(host.executor(), rate);
          if (!record.record.empty())
            recorder = std::make_unique<recording::RecordReplay>(
                host, composition::ClockKind::kVirtual, record, request.log_sink);
        };
        request.after_run = [&](composition::Host& host) {
          if (queue_period) final_queues = host.queue_report();
          if (!record.record.empty()) {
            recorder->finish();
            recorded_messages = recorder->recorder()->message_count();
            recorded_bytes = recorder->recorder()->bytes_written();
            recorded_topics = recorder->recorder()->topics().size();
            recorder.reset();
          }
        };
        const experiments::SimRunResult result = experiments::run_simulation(request);
        const auto& s = result.summary;
        std::printf("%s / %s / seed %llu: %s\n", s.field.c_str(), s.label.c_str(),
                    static_cast<unsigned long long>(request.seed),
                    s.score.success ? "SUCCESS" : "FAILURE");
        std::printf(
            "  lanes driven %zu/%zu, crops crushed %zu, in-lane MSE %.3g m^2 (%zu samples)\n",
            s.score.lanes_driven_count(), s.score.lanes_driven.size(), s.score.crushed.size(),
            s.score.mse, s.score.mse_samples);
        const std::string state = s.notes.count("final_state") ? s.notes.at("final_state") : "";
        const std::string reason = s.notes.count("final_reason") ? s.notes.at("final_reason") : "";
        std::printf("  %.1f s simulated in %.2f s wall (%.0fx real time)", s.sim_time, s.wall_time,
                    s.wall_time > 0 ? s.sim_time / s.wall_time : 0.0);
        if (!state.empty())
          std::printf("; navigation ended in %s%s%s", state.c_str(), reason.empty() ? "" : ": ",
                      reason.c_str());
        std::printf("\n");
        if (s.extra.count("findlines_time_median_s")) {
          std::printf(
              "  findlines: %.0f calls, median %.1f us, p99 %.1f us, %.1f points per scan\n",
              s.extra.at("findlines_calls"), s.extra.at("findlines_time_median_s") * 1e6,
              s.extra.at("findlines_time_p99_s") * 1e6, s.extra.at("points_per_scan_mean"));
        }
        if (!final_queues.empty()) std::printf("  queues at end: %s\n", final_queues.c_str());
        if (!record.record.empty()) {
          std::printf("  recorded %llu messages on %zu topics, %.1f MB: %s\n",
                      static_cast<unsigned long long>(recorded_messages), recorded_topics,
                      static_cast<double>(recorded_bytes) / 1e6,
                      std::filesystem::absolute(record.record).c_str());
        }
        const auto out = std::filesystem::absolute(request.out_dir);
        std::printf("  plot: %s\n  trajectory: %s\n  summary: %s\n  field: %s\n",
                    (out / "trajectory.svg").c_str(), (out / "trajectory.csv").c_str(),
                    (out / "summary.json").c_str(), (out / "field.csv").c_str());
        return 0;
      });
}
