// Speed targets of the simulated field: lidar scans per second on engrais4 (target >= 20,000 on
// one core) and the real-time factor of a scripted 5-minute drive.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engrais/sim/field.hpp"
#include "engrais/sim/lidar.hpp"
#include "engrais/sim/referee.hpp"
#include "engrais/sim/simulation.hpp"

namespace es = engrais::sim;

namespace {

// Poses along all five lanes of engrais4, with a little heading wobble.
std::vector<engrais::geometry::Pose2> lane_poses(const es::Field& f) {
  std::vector<engrais::geometry::Pose2> poses;
  for (int k = 0; k < f.layout.lane_count(); ++k) {
    for (double x = -0.5; x <= f.layout.crop_x_max + 0.5; x += 0.05) {
      poses.push_back({x, f.layout.lane_y(k) + 0.05 * std::sin(x), 0.1 * std::sin(0.7 * x)});
    }
  }
  return poses;
}

void scans_on_engrais4(benchmark::State& state, bool noise) {
  const es::Field field = es::load_field("engrais4", ENGRAIS_FIELDS_DIR);
  const es::PlantIndex index(field);
  es::LidarParams params = es::front_lidar_params();
  if (!noise) params.noise_sigma = 0.0;
  es::Lidar lidar(params);
  const auto poses = lane_poses(field);
  std::mt19937_64 rng(1);
  es::LaserScan scan;
  std::size_t i = 0, returns = 0;
  for (auto _ : state) {
    lidar.scan(index, poses[i], 0.0, &rng, scan);
    returns += static_cast<std::size_t>(std::count_if(scan.ranges.begin(), scan.ranges.end(),
                                                      [](float r) { return std::isfinite(r); }));
    benchmark::DoNotOptimize(scan.ranges.data());
    i = (i + 1) % poses.size();
  }
  state.SetItemsProcessed(state.iterations());  // items = scans
  state.counters["returns_per_scan"] =
      static_cast<double>(returns) / static_cast<double>(state.iterations());
}

void BM_FrontLidarScanEngrais4(benchmark::State& state) {
  scans_on_engrais4(state, true);
}
void BM_FrontLidarScanEngrais4Noiseless(benchmark::State& state) {
  scans_on_engrais4(state, false);
}

// Five minutes of lane driving with U-turns: physics 200 Hz, both lidars 40 Hz, scoring and the
// 20 Hz trajectory log. The real_time_factor counter is simulated seconds per wall second.
void BM_ScriptedFiveMinuteDrive(benchmark::State& state) {
  const es::Field field = es::load_field("engrais4", ENGRAIS_FIELDS_DIR);
  std::vector<es::TimedCommand> script;
  double t = 0.0;
  for (int leg = 0; leg < 6; ++leg) {
    script.push_back({t, {0.5, 0.5}});
    t += 52.0;
    // Half turn of radius D / 2 = 0.5 m, alternating left and right.
    const double v = 0.3, w = v / 0.5, dv = 0.5 * w * 0.55;
    script.push_back(
        {t, leg % 2 ? es::WheelSpeeds{v + dv, v - dv} : es::WheelSpeeds{v - dv, v + dv}});
    t += 3.14159265 / w;
  }
  const auto driver = es::ScriptedDriver::from_commands(script);
  constexpr double kDuration = 300.0;
  for (auto _ : state) {
    es::SimulationParams params;
    params.seed = 7;
    es::Simulation sim(field, params);
    es::Referee referee(field, {});
    es::run_refereed(sim, driver, kDuration, referee);
    benchmark::DoNotOptimize(referee.score().mse);
  }
  state.counters["real_time_factor"] = benchmark::Counter(
      kDuration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_FrontLidarScanEngrais4);
BENCHMARK(BM_FrontLidarScanEngrais4Noiseless);
BENCHMARK(BM_ScriptedFiveMinuteDrive)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
