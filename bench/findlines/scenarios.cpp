#include "scenarios.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "engrais/lidar_filter/lidar_filter.hpp"
#include "raycast.hpp"
#ifdef ENGRAIS_BENCH_USE_SIM
#include "engrais/sim/field.hpp"
#include "engrais/sim/lidar.hpp"
#include "engrais/sim/plant_index.hpp"
#endif

namespace engrais::findlines::bench {
namespace {

using testing::Stem;

constexpr double kStep = 0.5;
constexpr double kSpacing[] = {1.5, 1.0, 1.3, 1.0};

std::filesystem::path field_path(int k) {
  const std::string name = "engrais" + std::to_string(k + 1) + ".csv";
  for (const char* dir : {ENGRAIS_FIELDS_DIR, ENGRAIS_SHARED_FIELDS_DIR}) {
    if (std::filesystem::exists(std::filesystem::path(dir) / name)) {
      return std::filesystem::path(dir) / name;
    }
  }
  throw std::runtime_error("bench_findlines: " + name + " not found");
}

std::vector<Stem> read_stems(const std::filesystem::path& path, double spacing) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // x,y,kind,radius
  std::vector<Stem> stems;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string x, y, kind, r;
    std::getline(ss, x, ',');
    std::getline(ss, y, ',');
    std::getline(ss, kind, ',');
    std::getline(ss, r, ',');
    Stem s{std::stod(x), std::stod(y), std::stod(r), -1};
    if (kind == "crop") s.row = static_cast<int>(std::lround((s.y + spacing / 2) / spacing));
    stems.push_back(s);
  }
  return stems;
}

// Least-squares line of each row's crops in the field frame (rows are scattered in 2-4).
std::vector<std::pair<double, double>> fit_rows(const std::vector<Stem>& stems) {
  std::vector<std::pair<double, double>> rows;
  for (int k = 0; k < 6; ++k) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& s : stems) {
      if (s.row != k) continue;
      n += 1;
      sx += s.x;
      sy += s.y;
      sxx += s.x * s.x;
      sxy += s.x * s.y;
    }
    const double a = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    rows.emplace_back(a, (sy - a * sx) / n);
  }
  return rows;
}

// Row y = a x + b of the field frame in the sensor frame; visible when >= 5 returns lie on it.
TrueRow true_row(double a, double b, const geometry::Pose2& sensor,
                 const geometry::PointSet& points) {
  const auto t = testing::line_in_sensor(a, b, sensor);
  int near = 0;
  for (const auto& p : points) {
    near += std::abs(t.slope * p.x - p.y + t.intercept) / std::sqrt(t.slope * t.slope + 1) < 0.1;
  }
  return {t.slope, t.intercept, near >= 5};
}

std::vector<ScanCase> build() {
  std::vector<ScanCase> out;
  std::mt19937_64 rng(2024);
  for (int f = 0; f < 4; ++f) {
    const auto path = field_path(f);
    const double D = kSpacing[f];
    const auto stems = read_stems(path, D);
    const auto rows = fit_rows(stems);
    double x_max = 0;
    for (const auto& s : stems) x_max = std::max(x_max, s.x);
#ifdef ENGRAIS_BENCH_USE_SIM
    const sim::Field field = sim::load_field_csv(path);
    const sim::PlantIndex index(field);
    sim::Lidar lidars[2] = {sim::Lidar(sim::front_lidar_params()),
                            sim::Lidar(sim::back_lidar_params())};
    sim::LaserScan scan;
#endif
    for (int lane = 0; lane < 5; ++lane) {
      for (double x = 0.5; x <= x_max - 0.5; x += kStep) {
        const geometry::Pose2 robot{x, lane * D + 0.12 * std::sin(x / 2.3 + lane),
                                    8.0 * std::numbers::pi / 180 * std::sin(x / 3.0 + lane)};
        for (int lidar = 0; lidar < 2; ++lidar) {
          const geometry::Pose2 mount{lidar == 0 ? 0.5 : -0.5, 0.0,
                                      lidar == 0 ? 0.0 : std::numbers::pi};
          const geometry::Pose2 sensor{robot.apply({mount.x, mount.y, 1.0}).x,
                                       robot.apply({mount.x, mount.y, 1.0}).y,
                                       robot.yaw + mount.yaw};
          ScanCase c;
          c.field = path.stem().string();
          c.lidar = lidar;
#ifdef ENGRAIS_BENCH_USE_SIM
          lidars[lidar].scan(index, robot, 0.0, &rng, scan);
          c.points = lidar_filter::scan_to_points(
              {scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max});
#else
          const auto scan = testing::cast_scan(stems, sensor, testing::ScanSpec{}, rng);
          c.points = lidar_filter::scan_to_points(
              {scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max});
#endif
          for (const auto& [a, b] : rows) c.rows.push_back(true_row(a, b, sensor, c.points));
          out.push_back(std::move(c));
        }
      }
    }
  }
  return out;
}

std::vector<ScanCase> build_dense() {
  constexpr double kDenseSpacing = 0.6, kStemStep = 0.05;
  std::vector<Stem> stems;
  for (int row = -3; row <= 3; ++row) {
    for (double x = -6.0; x <= 6.0; x += kStemStep)
      stems.push_back({x, row * kDenseSpacing, 0.02, row});
  }
  std::vector<ScanCase> out;
  std::mt19937_64 rng(360);
  for (std::size_t k = 0; k < dense_scan_count(); ++k) {
    // Between two rows, up to 8 cm off the lane centre and 10 degrees off the rows.
    const auto step = static_cast<double>(k);
    const double lateral = kDenseSpacing / 2 + 0.08 * std::sin(0.7 * step);
    const double yaw = 10.0 * std::numbers::pi / 180 * std::sin(0.31 * step);
    const geometry::Pose2 sensor{0.05 * step - 5.0, lateral,
                                 yaw + (k % 2 == 0 ? 0.0 : std::numbers::pi)};
    const auto scan = testing::cast_scan(stems, sensor, testing::ScanSpec{}, rng);
    ScanCase c;
    c.field = "dense";
    c.lidar = static_cast<int>(k % 2);
    c.points = lidar_filter::scan_to_points(
        {scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max});
    for (int row = -3; row <= 3; ++row) {
      c.rows.push_back(true_row(0.0, row * kDenseSpacing, sensor, c.points));
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

const std::vector<ScanCase>& dense_scans() {
  static const std::vector<ScanCase> scans = build_dense();
  return scans;
}

std::size_t dense_scan_count() {
  return 200;
}

const std::vector<ScanCase>& all_scans() {
  static const std::vector<ScanCase> scans = build();
  return scans;
}

const char* renderer_name() {
#ifdef ENGRAIS_BENCH_USE_SIM
  return "engrais_sim";
#else
  return "test ray-caster";
#endif
}

}  // namespace engrais::findlines::bench
