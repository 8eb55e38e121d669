// What the corridor check makes of a field's plants and of a person's legs, scan by scan, with the
// realistic profile's lidar (2 cm range noise, 2 % dropped returns) and no closed loop: the
// measurement behind the corridor's row rule (engrais::obstacle, corridor.hpp).
//   corridor_survey fields [FIELD...]    every lane of each field (default: the paper fields), the
//       robot at offsets up to 8 cm from the lane centre and turned up to 0.2 rad: scans blocked,
//       by pose, and the widths of every blob in the corridor
//   corridor_survey legs [FIELD]         a standing person (two 0.12 m legs 0.2 m apart, across or
//       along the lane) 1.6 m ahead at every lateral position: the widths the legs read, and the
//       share of scans blocked by how far the nearer leg's inner edge is from the robot's centre
//       line, across the rows
//   corridor_survey pose FIELD X Y YAW   one pose: the blobs of a few scans
// The rows' direction handed to the check is the true one (the lane estimate's in the graph).
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "engrais/obstacle/corridor.hpp"
#include "engrais/sim/field.hpp"
#include "engrais/sim/lidar.hpp"
#include "engrais/sim/plant_index.hpp"

namespace {

using engrais::geometry::Point2;
using engrais::geometry::Pose2;
namespace eo = engrais::obstacle;
namespace es = engrais::sim;

class Survey {
 public:
  Survey() : lidar_(params()) {}

  // One front-lidar scan from `pose` (robot, world frame), checked with the rows along x.
  eo::CorridorReport check(const es::PlantIndex& plants, const Pose2& pose,
                           const es::ObstacleShapes* obstacles = nullptr) {
    lidar_.scan(plants, pose, 0.0, &noise_, scan_, &dropouts_, obstacles);
    const Pose2 mount = lidar_.params().mount;
    points_.resize(scan_.ranges.size());
    for (std::size_t i = 0; i < scan_.ranges.size(); ++i) {
      const double r = scan_.ranges[i];
      const double a = scan_.angle_min + static_cast<double>(i) * scan_.angle_increment;
      points_[i] =
          std::isfinite(r) ? mount.apply({r * std::cos(a), r * std::sin(a)}) : Point2{NAN, NAN};
    }
    blobs_ = eo::corridor_blobs(points_, {mount.x, mount.y}, +1, corridor_,
                                lidar_.angle_increment(), -pose.yaw);
    return eo::check_corridor(points_, {mount.x, mount.y}, +1, corridor_, lidar_.angle_increment(),
                              -pose.yaw);
  }
  const std::vector<eo::Blob>& blobs() const { return blobs_; }

 private:
  static es::LidarParams params() {
    es::LidarParams p = es::front_lidar_params();
    p.noise_sigma = 0.02;  // the realistic profile's
    p.dropout_probability = 0.02;
    return p;
  }
  es::Lidar lidar_;
  eo::CorridorParams corridor_;
  std::mt19937_64 noise_{1}, dropouts_{2};
  es::LaserScan scan_;
  std::vector<Point2> points_;
  std::vector<eo::Blob> blobs_;
};

void survey_field(Survey& survey, const std::string& name) {
  const es::Field field = es::load_field(name, ENGRAIS_FIELDS_DIR);
  const es::PlantIndex plants(field);
  long scans = 0, blocked = 0;
  std::map<std::pair<int, int>, long> by_pose;  // (offset cm, yaw crad): scans blocked
  std::map<int, long> widths;                   // cm: blobs
  for (int lane = 0; lane < field.layout.lane_count(); ++lane) {
    const auto line = field.layout.lane(lane);
    for (double x = field.layout.crop_x_min - 1.0; x < field.layout.crop_x_max; x += 0.1)
      for (const double offset : {-0.08, -0.04, 0.0, 0.04, 0.08})
        for (const double yaw : {-0.2, -0.1, 0.0, 0.1, 0.2}) {
          const auto r = survey.check(plants, {x, line.centre.y_at(x) + offset, yaw});
          ++scans;
          auto& n = by_pose[{static_cast<int>(std::lround(offset * 100)),
                             static_cast<int>(std::lround(yaw * 100))}];
          if (r.blocked) ++blocked, ++n;
          for (const auto& b : survey.blobs()) ++widths[static_cast<int>(b.width * 100)];
        }
  }
  std::printf("%s: %ld of %ld scans blocked\n  by pose (offset cm, yaw crad):", name.c_str(),
              blocked, scans);
  for (const auto& [k, v] : by_pose) std::printf(" (%d,%d):%ld", k.first, k.second, v);
  std::printf("\n  blob widths (cm: blobs):");
  for (const auto& [k, v] : widths) std::printf(" %d:%ld", k, v);
  std::printf("\n");
}

void survey_legs(Survey& survey, const std::string& name) {
  const es::Field field = es::load_field(name, ENGRAIS_FIELDS_DIR);
  const es::PlantIndex plants(field);
  std::map<int, std::pair<long, long>> by_edge;  // inner edge cm: blocked, scans
  std::map<int, long> leg_widths;                // cm: blobs
  for (int lane = 0; lane < field.layout.lane_count(); ++lane) {
    const auto line = field.layout.lane(lane);
    for (double x = 1.0; x < field.layout.crop_x_max - 3.0; x += 0.37)
      for (const double offset : {-0.04, 0.0, 0.04})
        for (const double yaw : {-0.05, 0.0, 0.05})
          for (int step = -12; step <= 12; ++step)
            for (const bool along : {false, true}) {
              const Pose2 pose{x, line.centre.y_at(x) + offset, yaw};
              const double px = x + 1.6, py = line.centre.y_at(px) + 0.05 * step;
              es::ObstacleShapes legs;
              const double dx = along ? 0.1 : 0.0, dy = along ? 0.0 : 0.1;
              legs.circles = {{px - dx, py - dy, 0.06}, {px + dx, py + dy, 0.06}};
              double edge = 1e9;
              for (const auto& k : legs.circles)
                edge = std::min(edge, std::abs(k.y - pose.y) - k.r);
              auto& e = by_edge[static_cast<int>(std::floor(edge * 100))];
              ++e.second;
              if (survey.check(plants, pose, &legs).blocked) ++e.first;
              // The width of each blob centred within a leg's radius of the centre of a leg wholly
              // inside the corridor (one reaching out of it is seen in part).
              for (const auto& b : survey.blobs()) {
                const Point2 w = pose.apply(b.centre);
                for (const auto& k : legs.circles)
                  if (std::abs(k.y - pose.y) + k.r <= 0.40 &&
                      std::hypot(w.x - k.x, w.y - k.y) < k.r)
                    ++leg_widths[static_cast<int>(b.width * 100)];
              }
            }
  }
  std::printf(
      "%s, a standing person 1.6 m ahead: scans blocked by the nearer leg's inner edge "
      "(cm from the robot's centre line, across the rows)\n",
      name.c_str());
  std::printf("  widths of legs inside the corridor (cm: blobs):");
  for (const auto& [k, v] : leg_widths) std::printf(" %d:%ld", k, v);
  std::printf("\n");
  for (const auto& [k, v] : by_edge)
    if (k < 50)
      std::printf("  %3d: %5ld of %5ld (%.2f)\n", k, v.first, v.second,
                  static_cast<double>(v.first) / static_cast<double>(v.second));
}

void survey_pose(Survey& survey, const std::string& name, const Pose2& pose) {
  const es::Field field = es::load_field(name, ENGRAIS_FIELDS_DIR);
  const es::PlantIndex plants(field);
  for (int k = 0; k < 5; ++k) {
    const auto r = survey.check(plants, pose);
    std::printf("scan %d: %s\n", k, r.blocked ? r.what.c_str() : "clear");
    for (const auto& b : survey.blobs()) {
      const Point2 w = pose.apply(b.centre);
      std::printf(
          "  blob robot (%.2f, %.2f) world (%.2f, %.2f): %.3f m wide, %zu returns, inner "
          "edge %.2f m%s\n",
          b.centre.x, b.centre.y, w.x, w.y, b.width, b.points, b.inner,
          b.row_plant ? ", a row's plant" : "");
    }
  }
}

int usage() {
  std::fprintf(stderr,
               "usage: corridor_survey fields [FIELD...] | legs [FIELD] | pose FIELD X Y YAW\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return usage();
  try {
    Survey survey;
    if (args[0] == "fields") {
      std::vector<std::string> fields(args.begin() + 1, args.end());
      if (fields.empty()) fields = {"engrais1", "engrais2", "engrais3", "engrais4"};
      for (const auto& f : fields) survey_field(survey, f);
    } else if (args[0] == "legs" && args.size() <= 2) {
      survey_legs(survey, args.size() == 2 ? args[1] : "engrais2");
    } else if (args[0] == "pose" && args.size() == 5) {
      survey_pose(survey, args[1], {std::stod(args[2]), std::stod(args[3]), std::stod(args[4])});
    } else {
      return usage();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "corridor_survey: %s\n", e.what());
    return 2;
  }
  return 0;
}
