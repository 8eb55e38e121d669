#include "engrais/navigation/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "engrais/navigation/control_inputs.hpp"

namespace engrais::navigation {

namespace {

bool finite_line(const geometry::Line& l) {
  return std::isfinite(l.slope) && std::isfinite(l.intercept) && std::isfinite(l.x_min) &&
         std::isfinite(l.x_max);
}

const char* lidar_name(LidarId id) {
  return id == LidarId::Front ? "front" : "back";
}

}  // namespace

LineFusion::LineFusion(FusionParams params) : params_(std::move(params)) {}

bool LineFusion::transform(const geometry::Pose2& pose, const geometry::Line& in,
                           double max_abs_slope, geometry::Line& out) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  // Direction (1, a) rotated; the slope of the result is its dy/dx.
  const double dx = c - s * in.slope;
  const double dy = s + c * in.slope;
  if (std::abs(dx) < 1e-9 || std::abs(dy / dx) > max_abs_slope) return false;
  const double slope = dy / dx;
  const geometry::Point2 p0 = pose.apply({in.x_min, in.y_at(in.x_min)});
  const geometry::Point2 p1 = pose.apply({in.x_max, in.y_at(in.x_max)});
  out = in;
  out.slope = slope;
  out.intercept = 0.5 * (p0.y + p1.y) - slope * 0.5 * (p0.x + p1.x);
  out.x_min = std::min(p0.x, p1.x);
  out.x_max = std::max(p0.x, p1.x);
  out.predicted = false;
  return true;
}

bool LineFusion::same(const geometry::Line& a, const geometry::Line& b) const {
  return std::abs(a.slope - b.slope) <= params_.same_slope_tolerance &&
         std::abs(a.intercept - b.intercept) <= params_.same_intercept_tolerance;
}

void LineFusion::merge_into(geometry::Line& into, const geometry::Line& other) {
  // Inverse-variance weights (control_inputs.hpp): a short segment of a row end extrapolated to
  // the robot centre must not pull a long row through it; for equal extents at equal
  // distances this is the support weighting. Energy stays support-weighted.
  const double sa = slope_weight(into), sb = slope_weight(other);
  const double oa = offset_weight(into), ob = offset_weight(other);
  const double wa = static_cast<double>(std::max<std::size_t>(into.support, 1));
  const double wb = static_cast<double>(std::max<std::size_t>(other.support, 1));
  into.slope = (sa * into.slope + sb * other.slope) / (sa + sb);
  into.intercept = (oa * into.intercept + ob * other.intercept) / (oa + ob);
  into.energy = (wa * into.energy + wb * other.energy) / (wa + wb);
  into.x_min = std::min(into.x_min, other.x_min);
  into.x_max = std::max(into.x_max, other.x_max);
  into.support = into.support + other.support;
}

AddResult LineFusion::add(LidarId lidar, const geometry::LineList& lines,
                          const geometry::PointSet& points) {
  AddResult result;
  const geometry::Pose2& pose = lidar == LidarId::Front ? params_.front_pose : params_.back_pose;
  const unsigned bit = lidar == LidarId::Front ? 1u : 2u;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& in = lines[i];
    const std::string where = std::string(lidar_name(lidar)) + " line " + std::to_string(i);
    if (!finite_line(in)) {
      result.rejected.push_back(where + ": non-finite slope, intercept or extent");
      continue;
    }
    geometry::Line robot;
    if (!transform(pose, in, params_.max_abs_slope, robot)) {
      ++result.dropped;
      continue;
    }
    // Closest matching model only: fusing one line into every match merges neighbouring rows.
    std::size_t best = lines_.size();
    double best_cost = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < lines_.size(); ++k) {
      if (!same(lines_[k], robot)) continue;
      const double cost =
          std::abs(lines_[k].slope - robot.slope) / params_.same_slope_tolerance +
          std::abs(lines_[k].intercept - robot.intercept) / params_.same_intercept_tolerance;
      if (cost < best_cost) {
        best_cost = cost;
        best = k;
      }
    }
    if (best == lines_.size()) {
      lines_.push_back(robot);
      masks_.push_back(bit);
    } else {
      merge_into(lines_[best], robot);
      masks_[best] |= bit;
    }
    ++result.accepted;
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.weight)) {
      result.rejected.push_back(std::string(lidar_name(lidar)) + " point " + std::to_string(i) +
                                ": non-finite");
      continue;
    }
    points_.push_back(pose.apply(p));
  }
  return result;
}

FusedWindow LineFusion::take() {
  // Running means can drift two models into one row; merge such pairs, closest first.
  for (bool merged = true; merged;) {
    merged = false;
    double best_cost = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 0;
    for (std::size_t i = 0; i < lines_.size(); ++i)
      for (std::size_t j = i + 1; j < lines_.size(); ++j) {
        if (!same(lines_[i], lines_[j])) continue;
        const double cost = std::abs(lines_[i].slope - lines_[j].slope) +
                            std::abs(lines_[i].intercept - lines_[j].intercept);
        if (cost < best_cost) {
          best_cost = cost;
          bi = i;
          bj = j;
        }
      }
    if (std::isfinite(best_cost)) {
      merge_into(lines_[bi], lines_[bj]);
      masks_[bi] |= masks_[bj];
      lines_.erase(lines_.begin() + static_cast<std::ptrdiff_t>(bj));
      masks_.erase(masks_.begin() + static_cast<std::ptrdiff_t>(bj));
      merged = true;
    }
  }
  FusedWindow out{std::move(lines_), std::move(masks_), std::move(points_)};
  lines_.clear();
  masks_.clear();
  points_.clear();
  return out;
}

}  // namespace engrais::navigation
