// engrais::SimulatedField: stands in for both lidars and both wheels, and referees the run.
// It steps the simulated robot at a fixed physics rate on the graph clock, publishes each lidar's
// scan, each wheel's status (as the Ez-Wheel bridge does) and the true pose, takes wheel
// commands, writes trajectory.csv as the run goes and at the end summary.json and
// trajectory.svg (ground truth computed from the true pose only). Front ends (engrais-sim,
// engrais-bench) read the run's results from it after the host has run. With `keep_history:
// false` nothing it holds grows with the run's length (engrais-sim, a soak): no trajectory nor
// findlines call is kept in memory, and the summary's findlines percentiles come from a
// histogram of 1 % bins.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engrais/composition/component.hpp"
#include "engrais/sim/run_outputs.hpp"
#include "engrais/sim/simulation.hpp"
#include "engrais/statistics/log_histogram.hpp"

namespace engrais::drivers {

class SimulatedFieldComponent final : public composition::Component {
 public:
  explicit SimulatedFieldComponent(composition::Context& context);
  void start() override;
  void stop() override;

  const sim::Simulation& simulation() const { return *simulation_; }
  // The run's summary (score, times, findlines statistics); complete once stop() has run.
  const sim::RunSummary& summary() const { return summary_; }
  // (input points, wall seconds) of every findlines call seen on the timing topics (empty with
  // keep_history false).
  const std::vector<std::pair<double, double>>& findlines_calls() const { return calls_; }

 private:
  void step();
  void publish_scan(std::size_t lidar, composition::Time now);
  void on_nav_state(const engrais_msgs::msg::NavState& state);
  void finish_summary(double wall_seconds);

  composition::Context& context_;
  std::unique_ptr<sim::Simulation> simulation_;
  std::vector<composition::Publisher<sensor_msgs::msg::LaserScan>> scan_publishers_;
  composition::Publisher<engrais_msgs::msg::Pose2DStamped> truth_publisher_;
  composition::Publisher<engrais_msgs::msg::WheelStatus> left_status_;
  composition::Publisher<engrais_msgs::msg::WheelStatus> right_status_;
  std::string profile_;
  std::uint64_t truth_every_ = 4;
  std::uint64_t ticks_ = 0;
  std::string output_dir_;
  std::string label_;
  std::vector<std::string> end_states_;
  double linger_ = 1.0;
  // The motor bridges stop a wheel whose commands (or central's heartbeat) have gone silent; the
  // simulated wheels do the same after command_timeout (0: they keep the last command).
  double command_timeout_ = 0.0;
  std::optional<composition::Time> last_command_;
  bool command_timed_out_ = false;
  int lanes_ = 0;
  std::vector<std::size_t> lanes_required_;
  bool ending_ = false;
  std::string final_state_;
  std::string final_reason_;
  std::size_t obstacle_stops_ = 0;
  bool in_obstacle_stop_ = false;
  bool keep_history_ = true;
  std::vector<std::pair<double, double>> calls_;
  // Every call's figures in fixed memory, for the summary whether or not calls_ keeps them.
  std::size_t call_count_ = 0;
  double call_time_sum_ = 0.0;
  double call_points_sum_ = 0.0;
  statistics::LogHistogram call_times_{1e-7, 10.0, 0.01};
  std::optional<sim::TrajectoryCsvWriter> trajectory_csv_;
  sim::ThinnedTrajectory drawn_path_;
  std::chrono::steady_clock::time_point wall_start_;
  sim::RunSummary summary_;
};

}  // namespace engrais::drivers
