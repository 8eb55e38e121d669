#include "engrais/calibration/mount_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace engrais::calibration {

namespace {

double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

// A line of one scan in its lidar's own frame, as direction and signed distance from the lidar.
struct Observation {
  std::size_t scan = 0;
  double phi = 0.0;
  double r = 0.0;
};

// A row in the robot frame: direction within +-pi/2 of the heading, signed distance along the
// normal (-sin, cos) of that direction.
struct Row {
  double gamma = 0.0;
  double rho = 0.0;
};

// The unknowns: both yaws and the observable lateral offset difference. The anchor turns the
// difference into the two offsets.
struct Unknowns {
  double yaw_front = 0.0;
  double yaw_back = 0.0;
  double difference = 0.0;  // e_front - e_back
};

struct Mounts {
  geometry::Pose2 front, back;
};

Mounts corrected(const CalibrationParams& p, const Unknowns& u) {
  double e_front = 0.0, e_back = 0.0;
  switch (p.anchor) {
    case LateralAnchor::Mean:
      e_front = p.anchor_offset + 0.5 * u.difference;
      e_back = p.anchor_offset - 0.5 * u.difference;
      break;
    case LateralAnchor::Front:
      e_front = p.anchor_offset;
      e_back = p.anchor_offset - u.difference;
      break;
    case LateralAnchor::Back:
      e_back = p.anchor_offset;
      e_front = p.anchor_offset + u.difference;
      break;
  }
  Mounts m{p.front_nominal, p.back_nominal};
  m.front.y += e_front;
  m.front.yaw += u.yaw_front;
  m.back.y += e_back;
  m.back.yaw += u.yaw_back;
  return m;
}

Row to_robot(const geometry::Pose2& mount, const Observation& o) {
  double gamma = wrap(o.phi + mount.yaw);
  // r = n . (p - mount) for every point p of the row, so n . p = r + n . mount.
  double rho = o.r - std::sin(gamma) * mount.x + std::cos(gamma) * mount.y;
  if (std::cos(gamma) < 0.0) {
    gamma = wrap(gamma + std::numbers::pi);
    rho = -rho;
  }
  return {gamma, rho};
}

// Where a row seen from the robot at one instant lies from the robot after it moved by `m`
// (expressed at the start): turning about the centre keeps the distance, moving does not.
Row moved(const Row& row, const navigation::Motion& m) {
  return {wrap(row.gamma - m.dyaw),
          row.rho + std::sin(row.gamma) * m.dx - std::cos(row.gamma) * m.dy};
}

// The odometry's pose at each scan, in the frame of the first wheel reading; `breaks` counts the
// intervals the odometry did not know, so that two scans with the same count are joined by a
// known motion.
struct OdometryPose {
  double x = 0.0, y = 0.0, yaw = 0.0;
  std::size_t breaks = 0;
};

navigation::Motion between(const OdometryPose& a, const OdometryPose& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const double ex = b.x - a.x, ey = b.y - a.y;
  navigation::Motion m;
  m.dx = c * ex + s * ey;
  m.dy = -s * ex + c * ey;
  m.dyaw = b.yaw - a.yaw;
  m.distance = std::hypot(ex, ey);
  m.valid = a.breaks == b.breaks;
  return m;
}

struct TrackStep {
  std::size_t from = 0, to = 0;  // observation indices
  navigation::Motion motion;
};

struct Track {
  LidarId lidar = LidarId::Front;
  std::vector<TrackStep> steps;
  double along = 0.0;     // m driven
  double mean_rho = 0.0;  // graph's mounts, for counting rows
};

struct Pair {
  std::size_t front = 0, back = 0;   // observation indices
  navigation::Motion back_to_front;  // from the back scan's time to the front's
};

double median_abs(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end(),
                   [](double a, double b) { return std::abs(a) < std::abs(b); });
  return std::abs(*mid);
}

double huber(double normalised) {
  constexpr double k = 2.0;
  const double a = std::abs(normalised);
  return a <= k ? 1.0 : k / a;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

MountCalibrator::MountCalibrator(CalibrationParams params) : params_(std::move(params)) {
  navigation::WheelOdometry check(params_.odometry);  // validates the odometry parameters
  (void)check;
  if (!(params_.min_distance > 0) || !(params_.pair_max_dt >= 0) || !(params_.max_row_angle > 0))
    throw std::invalid_argument(
        "calibration: min_distance and max_row_angle must be positive, pair_max_dt >= 0");
}

void MountCalibrator::add_lines(LidarId lidar, double stamp, const geometry::LineList& lines) {
  if (!std::isfinite(stamp)) return;
  geometry::LineList kept;
  for (const auto& l : lines)
    if (std::isfinite(l.slope) && std::isfinite(l.intercept) && !l.predicted) kept.push_back(l);
  scans_.push_back({stamp, lidar, std::move(kept)});
}

void MountCalibrator::add_wheel(Wheel wheel, double stamp, double speed) {
  if (std::isfinite(stamp) && std::isfinite(speed)) readings_.push_back({stamp, wheel, speed});
}

CalibrationResult MountCalibrator::solve() const {
  const CalibrationParams& P = params_;
  CalibrationResult result;
  const auto refuse = [&](std::string why) {
    result.ok = false;
    result.reason = std::move(why);
    return result;
  };
  if (scans_.empty()) return refuse("no line sets: nothing was seen");
  if (readings_.empty())
    return refuse("no wheel status: the distance driven (odometry) is needed to tell the yaw");

  std::vector<Scan> scans = scans_;
  std::stable_sort(scans.begin(), scans.end(),
                   [](const Scan& a, const Scan& b) { return a.stamp < b.stamp; });
  std::vector<Reading> readings = readings_;
  std::stable_sort(readings.begin(), readings.end(),
                   [](const Reading& a, const Reading& b) { return a.stamp < b.stamp; });
  result.duration = scans.back().stamp - scans.front().stamp;

  // The odometry at every scan.
  std::vector<OdometryPose> poses(scans.size());
  {
    navigation::WheelOdometry odometry(P.odometry);
    OdometryPose pose;
    std::size_t next = 0;
    for (std::size_t k = 0; k < scans.size(); ++k) {
      while (next < readings.size() && readings[next].stamp <= scans[k].stamp) {
        odometry.add(readings[next].wheel, readings[next].stamp, readings[next].speed);
        ++next;
      }
      const navigation::Motion m = odometry.advance_to(scans[k].stamp);
      if (!m.valid) {
        ++pose.breaks;
      } else {
        const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
        pose.x += c * m.dx - s * m.dy;
        pose.y += s * m.dx + c * m.dy;
        pose.yaw += m.dyaw;
        result.distance += m.distance;
      }
      poses[k] = pose;
    }
  }

  // Every row-like line as an observation; per scan the range of its observations.
  const geometry::Pose2* nominal[2] = {&P.front_nominal, &P.back_nominal};
  std::vector<Observation> obs;
  std::vector<std::pair<std::size_t, std::size_t>> scan_obs(scans.size());
  for (std::size_t k = 0; k < scans.size(); ++k) {
    scan_obs[k].first = obs.size();
    const geometry::Pose2& mount = *nominal[static_cast<int>(scans[k].lidar)];
    for (const auto& l : scans[k].lines) {
      if (l.support < P.min_support) continue;
      const double phi = std::atan(l.slope);
      const Observation o{k, phi, l.intercept * std::cos(phi)};
      const Row row = to_robot(mount, o);
      if (std::abs(row.gamma) > P.max_row_angle || std::abs(row.rho) > P.max_row_distance) continue;
      obs.push_back(o);
    }
    scan_obs[k].second = obs.size();
  }
  const auto lidar_of = [&](const Observation& o) { return scans[o.scan].lidar; };
  const auto row_of = [&](const Mounts& m, std::size_t i) {
    return to_robot(lidar_of(obs[i]) == LidarId::Front ? m.front : m.back, obs[i]);
  };
  const Mounts graph{P.front_nominal, P.back_nominal};

  // Rows followed by each lidar from scan to scan (lidar-frame data, so the graph's mounts are
  // good enough to follow them: a mount error moves every scan's rows alike).
  std::vector<Track> tracks;
  std::vector<char> covered(scans.size(), 0);  // a track spans the interval ending at this scan
  for (const LidarId lidar : {LidarId::Front, LidarId::Back}) {
    struct Active {
      std::size_t track;
      std::size_t last_obs;
    };
    std::vector<Active> active;
    std::vector<Track> mine;
    for (std::size_t k = 0; k < scans.size(); ++k) {
      if (scans[k].lidar != lidar) continue;
      const double now = scans[k].stamp;
      std::erase_if(active, [&](const Active& a) {
        const Observation& last = obs[a.last_obs];
        return now - scans[last.scan].stamp > P.track_max_gap ||
               poses[last.scan].breaks != poses[k].breaks;
      });
      std::vector<char> taken(active.size(), 0);
      for (std::size_t i = scan_obs[k].first; i < scan_obs[k].second; ++i) {
        const Row here = row_of(graph, i);
        std::size_t best = active.size();
        double best_cost = std::numeric_limits<double>::infinity();
        for (std::size_t a = 0; a < active.size(); ++a) {
          if (taken[a]) continue;
          const Observation& last = obs[active[a].last_obs];
          const Row predicted =
              moved(row_of(graph, active[a].last_obs), between(poses[last.scan], poses[k]));
          const double dr = std::abs(here.rho - predicted.rho);
          const double dg = std::abs(wrap(here.gamma - predicted.gamma));
          if (dr > P.track_gate_distance || dg > P.track_gate_angle) continue;
          const double cost = dr / P.track_gate_distance + dg / P.track_gate_angle;
          if (cost < best_cost) {
            best_cost = cost;
            best = a;
          }
        }
        if (best == active.size()) {
          mine.push_back({lidar, {}, 0.0, here.rho});
          active.push_back({mine.size() - 1, i});
          taken.push_back(1);
          continue;
        }
        taken[best] = 1;
        Track& t = mine[active[best].track];
        const std::size_t from = active[best].last_obs;
        const navigation::Motion m = between(poses[obs[from].scan], poses[k]);
        t.steps.push_back({from, i, m});
        if (std::abs(m.dyaw) <= P.max_curvature * std::abs(m.dx)) t.along += std::abs(m.dx);
        active[best].last_obs = i;
      }
    }
    for (Track& t : mine) {
      if (t.along < P.min_track_distance) continue;
      double sum = 0.0;
      for (const TrackStep& s : t.steps) sum += row_of(graph, s.to).rho;
      t.mean_rho = sum / static_cast<double>(t.steps.size());
      for (const TrackStep& s : t.steps) {
        if (std::abs(s.motion.dyaw) > P.max_curvature * std::abs(s.motion.dx)) continue;
        for (std::size_t k = obs[s.from].scan + 1; k <= obs[s.to].scan; ++k) covered[k] = 1;
      }
      tracks.push_back(std::move(t));
    }
  }
  result.tracks = tracks.size();
  for (std::size_t k = 1; k < scans.size(); ++k) {
    if (!covered[k]) continue;
    const navigation::Motion m = between(poses[k - 1], poses[k]);
    if (m.valid) result.along_distance += std::abs(m.dx);
  }

  // Distinct rows: tracks whose mean distances lie more than 0.25 m apart.
  {
    std::vector<double> rhos;
    for (const Track& t : tracks) rhos.push_back(t.mean_rho);
    std::sort(rhos.begin(), rhos.end());
    double last = -std::numeric_limits<double>::infinity();
    for (const double r : rhos) {
      if (r - last > 0.25) {
        ++result.rows;
        (r > 0 ? result.rows_left : result.rows_right) += 1;
      }
      last = r;
    }
  }

  if (result.along_distance < P.min_distance) {
    if (result.distance >= P.min_distance)
      return refuse("turning the whole time: of " + fixed(result.distance, 1) + " m driven, only " +
                    fixed(result.along_distance, 1) +
                    " m went straight along rows the lidars followed (needs " +
                    fixed(P.min_distance, 1) + " m)");
    return refuse("too short: " + fixed(result.along_distance, 1) +
                  " m driven along rows the lidars followed (needs " + fixed(P.min_distance, 1) +
                  " m; " + fixed(result.distance, 1) + " m driven in all)");
  }
  if (result.rows < P.min_rows || result.rows_left == 0 || result.rows_right == 0)
    return refuse("too few rows: " + std::to_string(result.rows) + " followed (" +
                  std::to_string(result.rows_left) + " left of the robot, " +
                  std::to_string(result.rows_right) + " right; needs " +
                  std::to_string(P.min_rows) + " with one on each side)");

  // Scans of both lidars close enough in time to compare.
  std::vector<std::pair<std::size_t, std::size_t>> scan_pairs;  // (front scan, back scan)
  {
    std::size_t j = 0;
    std::vector<std::size_t> backs;
    for (std::size_t k = 0; k < scans.size(); ++k)
      if (scans[k].lidar == LidarId::Back) backs.push_back(k);
    for (std::size_t k = 0; k < scans.size(); ++k) {
      if (scans[k].lidar != LidarId::Front || backs.empty()) continue;
      while (j + 1 < backs.size() && std::abs(scans[backs[j + 1]].stamp - scans[k].stamp) <=
                                         std::abs(scans[backs[j]].stamp - scans[k].stamp))
        ++j;
      const std::size_t b = backs[j];
      if (std::abs(scans[b].stamp - scans[k].stamp) > P.pair_max_dt) continue;
      if (poses[b].breaks != poses[k].breaks) continue;
      scan_pairs.push_back({k, b});
    }
  }

  const auto pairs_for = [&](const Mounts& m, double gate_angle, double gate_distance) {
    std::vector<Pair> out;
    for (const auto& [fs, bs] : scan_pairs) {
      const navigation::Motion motion = between(poses[bs], poses[fs]);
      std::vector<char> used(scan_obs[bs].second - scan_obs[bs].first, 0);
      for (std::size_t f = scan_obs[fs].first; f < scan_obs[fs].second; ++f) {
        const Row rf = row_of(m, f);
        std::size_t best = 0;
        double best_cost = std::numeric_limits<double>::infinity();
        for (std::size_t b = scan_obs[bs].first; b < scan_obs[bs].second; ++b) {
          if (used[b - scan_obs[bs].first]) continue;
          const Row rb = moved(row_of(m, b), motion);
          const double dg = std::abs(wrap(rf.gamma - rb.gamma));
          const double dr = std::abs(rf.rho - rb.rho);
          if (dg > gate_angle || dr > gate_distance) continue;
          const double cost = dg / gate_angle + dr / gate_distance;
          if (cost < best_cost) {
            best_cost = cost;
            best = b;
          }
        }
        if (!std::isfinite(best_cost)) continue;
        used[best - scan_obs[bs].first] = 1;
        out.push_back({f, best, motion});
      }
    }
    return out;
  };

  // Residuals: per pair the angle and the distance between the two lidars' rows; per track the
  // row's drift across the view against the drift its direction and the motion predict, summed
  // over the track (the per-scan noise of the intermediate lines cancels).
  struct Scales {
    double pair_angle = 0.01, pair_distance = 0.01;  // one pair's scatter
    double correlation = 1.0;  // pairs that are not independent (the same stems, 5 mm apart)
  };
  const auto residuals = [&](const Unknowns& u, const std::vector<Pair>& pairs,
                             std::vector<double>& angle, std::vector<double>& distance,
                             std::vector<double>& drift, std::vector<double>& drift_var,
                             const Scales& sc) {
    const Mounts m = corrected(P, u);
    angle.clear();
    distance.clear();
    drift.clear();
    drift_var.clear();
    for (const Pair& p : pairs) {
      const Row rf = row_of(m, p.front);
      const Row rb = moved(row_of(m, p.back), p.back_to_front);
      angle.push_back(wrap(rf.gamma - rb.gamma));
      distance.push_back(rf.rho - rb.rho);
    }
    // A line's own scatter, from the pairs' (each pair holds two lines).
    const double s_rho = sc.pair_distance / std::sqrt(2.0);
    const double s_gamma = sc.pair_angle / std::sqrt(2.0);
    for (const Track& t : tracks) {
      double predicted = 0.0, var_dx = 0.0;
      for (const TrackStep& s : t.steps) {
        const Row a = row_of(m, s.from);
        predicted += std::sin(a.gamma) * s.motion.dx - std::cos(a.gamma) * s.motion.dy;
        var_dx += std::pow(std::cos(a.gamma) * s.motion.dx, 2);
      }
      const double seen = row_of(m, t.steps.back().to).rho - row_of(m, t.steps.front().from).rho;
      drift.push_back(seen - predicted);
      drift_var.push_back(2.0 * s_rho * s_rho + s_gamma * s_gamma * var_dx * sc.correlation);
    }
  };

  Unknowns u;
  Scales scales;
  std::vector<Pair> pairs;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  std::vector<double> angle, distance, drift, drift_var;
  for (int pass = 0; pass < 3; ++pass) {
    const Mounts m = corrected(P, u);
    pairs = pass == 0 ? pairs_for(m, P.pair_gate_angle, P.pair_gate_distance)
                      : pairs_for(m, P.pair_gate_angle_fine, P.pair_gate_distance_fine);
    if (pairs.size() < P.min_pairs) {
      return refuse("the lidars saw the same row at once only " + std::to_string(pairs.size()) +
                    " times (needs " + std::to_string(P.min_pairs) + ")");
    }
    // Scales from this association's residuals (median absolute deviation, so mismatched
    // pairs do not inflate them).
    residuals(u, pairs, angle, distance, drift, drift_var, scales);
    const auto centred_mad = [](std::vector<double> v) {
      std::vector<double> c = v;
      std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2), c.end());
      const double med = c[c.size() / 2];
      for (double& x : v) x -= med;
      return 1.4826 * median_abs(std::move(v));
    };
    scales.pair_angle = std::max(1e-4, centred_mad(angle));
    scales.pair_distance = std::max(1e-4, centred_mad(distance));
    // Consecutive pairs of one row see nearly the same stems; count one independent pair per
    // 0.5 m driven per row.
    const double rows_per_scan =
        static_cast<double>(pairs.size()) / static_cast<double>(scan_pairs.size());
    const double independent = std::max(1.0, result.along_distance / 0.5 * rows_per_scan);
    scales.correlation = std::max(1.0, static_cast<double>(pairs.size()) / independent);

    // Gauss-Newton with Huber weights, numeric Jacobian (three unknowns).
    for (int iteration = 0; iteration < 4; ++iteration) {
      residuals(u, pairs, angle, distance, drift, drift_var, scales);
      const auto stack = [&](const std::vector<double>& a, const std::vector<double>& d,
                             const std::vector<double>& r, const std::vector<double>& rv) {
        Eigen::VectorXd v(static_cast<Eigen::Index>(a.size() + d.size() + r.size()));
        Eigen::Index i = 0;
        for (double x : a) v[i++] = x / scales.pair_angle;
        for (double x : d) v[i++] = x / scales.pair_distance;
        for (std::size_t k = 0; k < r.size(); ++k) v[i++] = r[k] / std::sqrt(rv[k]);
        return v;
      };
      const Eigen::VectorXd r0 = stack(angle, distance, drift, drift_var);
      Eigen::MatrixXd J(r0.size(), 3);
      for (int j = 0; j < 3; ++j) {
        constexpr double h = 1e-6;
        Unknowns up = u, down = u;
        double* pu = j == 0 ? &up.yaw_front : j == 1 ? &up.yaw_back : &up.difference;
        double* pd = j == 0 ? &down.yaw_front : j == 1 ? &down.yaw_back : &down.difference;
        *pu += h;
        *pd -= h;
        std::vector<double> a1, d1, r1, v1, a2, d2, r2, v2;
        residuals(up, pairs, a1, d1, r1, v1, scales);
        residuals(down, pairs, a2, d2, r2, v2, scales);
        // The variances stay those of u, so that only the residuals move.
        J.col(j) = (stack(a1, d1, r1, drift_var) - stack(a2, d2, r2, drift_var)) / (2.0 * h);
      }
      Eigen::VectorXd w(r0.size());
      const Eigen::Index n_pairs = static_cast<Eigen::Index>(2 * pairs.size());
      for (Eigen::Index i = 0; i < r0.size(); ++i)
        w[i] = huber(r0[i]) / (i < n_pairs ? scales.correlation : 1.0);
      const Eigen::MatrixXd JtW = J.transpose() * w.asDiagonal();
      information = JtW * J;
      const Eigen::Vector3d step = information.ldlt().solve(-JtW * r0);
      if (!step.allFinite()) return refuse("too little information: the estimate is singular");
      u.yaw_front += step[0];
      u.yaw_back += step[1];
      u.difference += step[2];
      if (step.cwiseAbs().maxCoeff() < 1e-7) break;
    }
  }
  residuals(u, pairs, angle, distance, drift, drift_var, scales);
  const auto rms = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x * x;
    return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
  };
  result.pairs = pairs.size();
  result.pair_angle_rms = rms(angle);
  result.pair_distance_rms = rms(distance);

  const Eigen::Matrix3d covariance = information.inverse();
  const double s_front = std::sqrt(std::max(0.0, covariance(0, 0)));
  const double s_back = std::sqrt(std::max(0.0, covariance(1, 1)));
  const double s_diff = std::sqrt(std::max(0.0, covariance(2, 2)));
  const Mounts m = corrected(P, u);
  result.front_mount = m.front;
  result.back_mount = m.back;
  result.front = {m.front.yaw - P.front_nominal.yaw, m.front.y - P.front_nominal.y, s_front, 0.0};
  result.back = {m.back.yaw - P.back_nominal.yaw, m.back.y - P.back_nominal.y, s_back, 0.0};
  switch (P.anchor) {
    case LateralAnchor::Mean:
      result.front.lateral_sigma = result.back.lateral_sigma = 0.5 * s_diff;
      break;
    case LateralAnchor::Front:
      result.back.lateral_sigma = s_diff;
      break;
    case LateralAnchor::Back:
      result.front.lateral_sigma = s_diff;
      break;
  }
  result.offset_difference = u.difference;
  result.offset_difference_sigma = s_diff;
  if (!std::isfinite(s_front + s_back + s_diff) || std::max(s_front, s_back) > P.max_yaw_sigma ||
      s_diff > P.max_offset_sigma) {
    return refuse("too little information: one standard deviation of the yaws " +
                  fixed(s_front * 180.0 / std::numbers::pi, 3) + " and " +
                  fixed(s_back * 180.0 / std::numbers::pi, 3) + " deg (at most " +
                  fixed(P.max_yaw_sigma * 180.0 / std::numbers::pi, 3) +
                  "), of the offset difference " + fixed(s_diff * 1000.0, 1) + " mm (at most " +
                  fixed(P.max_offset_sigma * 1000.0, 1) + "); drive further along the rows");
  }
  result.ok = true;
  return result;
}

}  // namespace engrais::calibration
