#include "engrais/navigation/lane_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace engrais::navigation {

const char* to_string(LaneUpdate u) {
  switch (u) {
    case LaneUpdate::None:
      return "none";
    case LaneUpdate::Accepted:
      return "accepted";
    case LaneUpdate::Rejected:
      return "rejected";
    case LaneUpdate::Restarted:
      return "restarted";
    case LaneUpdate::Started:
      return "started";
  }
  return "unknown";
}

LaneEstimator::LaneEstimator(LaneEstimatorParams params) : params_(params) {
  const auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!non_negative(params_.offset_noise) || !non_negative(params_.angle_noise) ||
      !non_negative(params_.spin_noise) || !non_negative(params_.unknown_motion_offset) ||
      !non_negative(params_.unknown_motion_angle) || !positive(params_.row_scatter) ||
      !positive(params_.min_offset_sigma) || !positive(params_.min_angle_sigma) ||
      !positive(params_.gate) || params_.max_rejects < 0 ||
      !non_negative(params_.restart_min_information))
    throw std::invalid_argument(
        "lane estimator: noises must be >= 0, row_scatter, minimum sigmas and gate > 0, "
        "max_rejects and restart_min_information >= 0");
  reset();
}

void LaneEstimator::reset() {
  valid_ = false;
  x_[0] = x_[1] = 0.0;
  p_[0][0] = p_[0][1] = p_[1][0] = p_[1][1] = 0.0;
  along_ = unobserved_ = 0.0;
  rejects_ = 0;
  information_ = 0.0;
  last_distance_ = std::numeric_limits<double>::quiet_NaN();
}

void LaneEstimator::predict(const Motion& m) {
  if (!valid_) return;
  if (!m.valid) {
    p_[0][0] += params_.unknown_motion_offset * params_.unknown_motion_offset;
    p_[1][1] += params_.unknown_motion_angle * params_.unknown_motion_angle;
    return;
  }
  const double ca = std::cos(x_[1]), sa = std::sin(x_[1]);
  // Jacobian of c' with respect to alpha; c' does not depend on c otherwise than 1:1.
  const double j = ca * m.dx + sa * m.dy;
  x_[0] += sa * m.dx - ca * m.dy;
  x_[1] -= m.dyaw;
  along_ += j;
  unobserved_ += m.distance;
  // P' = F P F^T + Q with F = [[1, j], [0, 1]].
  const double p00 = p_[0][0] + 2.0 * j * p_[0][1] + j * j * p_[1][1];
  const double p01 = p_[0][1] + j * p_[1][1];
  p_[0][0] = p00;
  p_[0][1] = p_[1][0] = p01;
  const double d = m.distance, turn = std::abs(m.dyaw);
  p_[0][0] += params_.offset_noise * params_.offset_noise * d;
  p_[1][1] += params_.angle_noise * params_.angle_noise * d +
              params_.spin_noise * params_.spin_noise * turn;
}

LaneUpdate LaneEstimator::correct(const std::optional<double>& centre,
                                  const std::optional<double>& angle, double offset_information,
                                  double slope_information) {
  const bool has_c = centre && std::isfinite(*centre) && offset_information > 0.0;
  const bool has_a = angle && std::isfinite(*angle) && slope_information > 0.0;
  if (!has_c && !has_a) return LaneUpdate::None;
  const double s2 = params_.row_scatter * params_.row_scatter;
  const double rc =
      has_c ? std::max(s2 / offset_information, params_.min_offset_sigma * params_.min_offset_sigma)
            : 0.0;
  // A least-squares slope over n points spread on a length L has variance 12 s^2 / (n L^2).
  const double ra = has_a ? std::max(12.0 * s2 / slope_information,
                                     params_.min_angle_sigma * params_.min_angle_sigma)
                          : 0.0;
  const auto start = [&] {
    valid_ = true;
    // A missing half starts uncertain enough for any later measurement to settle it.
    x_[0] = has_c ? *centre : 0.0;
    x_[1] = has_a ? *angle : 0.0;
    p_[0][0] = has_c ? rc : 1.0;
    p_[1][1] = has_a ? ra : 1.0;
    p_[0][1] = p_[1][0] = 0.0;
    unobserved_ = 0.0;
    rejects_ = 0;
    information_ = has_c ? offset_information : 0.0;
  };
  if (!valid_) {
    if (!has_c || !has_a) return LaneUpdate::None;  // the first estimate needs both
    start();
    last_distance_ = 0.0;
    return LaneUpdate::Started;
  }
  // Innovation and its covariance over the measured components only.
  double nu[2] = {has_c ? *centre - x_[0] : 0.0, has_a ? *angle - x_[1] : 0.0};
  double s[2][2] = {{p_[0][0] + rc, p_[0][1]}, {p_[1][0], p_[1][1] + ra}};
  if (!has_c) s[0][0] = 1.0, s[0][1] = s[1][0] = 0.0, nu[0] = 0.0;
  if (!has_a) s[1][1] = 1.0, s[0][1] = s[1][0] = 0.0, nu[1] = 0.0;
  const double det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
  if (!(det > 0.0)) return LaneUpdate::None;
  const double si[2][2] = {{s[1][1] / det, -s[0][1] / det}, {-s[1][0] / det, s[0][0] / det}};
  const double d2 =
      nu[0] * (si[0][0] * nu[0] + si[0][1] * nu[1]) + nu[1] * (si[1][0] * nu[0] + si[1][1] * nu[1]);
  last_distance_ = d2;
  if (!(d2 <= params_.gate)) {
    const bool weak = has_c && information_ > 0.0 &&
                      offset_information < params_.restart_min_information * information_;
    if (!weak && ++rejects_ > params_.max_rejects && has_c && has_a) {
      start();
      return LaneUpdate::Restarted;
    }
    return LaneUpdate::Rejected;
  }
  rejects_ = 0;
  // K = P H^T S^-1 with H selecting the measured components (S^-1 zeroed where unmeasured).
  double sm[2][2] = {{has_c ? si[0][0] : 0.0, (has_c && has_a) ? si[0][1] : 0.0},
                     {(has_c && has_a) ? si[1][0] : 0.0, has_a ? si[1][1] : 0.0}};
  double k[2][2];
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) k[r][c] = p_[r][0] * sm[0][c] + p_[r][1] * sm[1][c];
  x_[0] += k[0][0] * nu[0] + k[0][1] * nu[1];
  x_[1] += k[1][0] * nu[0] + k[1][1] * nu[1];
  // P = (I - K H) P; H = I on the measured components.
  const double h[2] = {has_c ? 1.0 : 0.0, has_a ? 1.0 : 0.0};
  double ikh[2][2] = {{1.0 - k[0][0] * h[0], -k[0][1] * h[1]},
                      {-k[1][0] * h[0], 1.0 - k[1][1] * h[1]}};
  double np[2][2];
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) np[r][c] = ikh[r][0] * p_[0][c] + ikh[r][1] * p_[1][c];
  p_[0][0] = np[0][0];
  p_[1][1] = np[1][1];
  p_[0][1] = p_[1][0] = 0.5 * (np[0][1] + np[1][0]);
  if (has_c) {
    unobserved_ = 0.0;
    information_ = information_ > 0.0 ? information_ + 0.35 * (offset_information - information_)
                                      : offset_information;
  }
  return LaneUpdate::Accepted;
}

void LaneEstimator::shift_lanes(int lanes, double row_spacing) {
  if (!valid_ || lanes == 0 || !(row_spacing > 0.0)) return;
  x_[0] += static_cast<double>(lanes) * row_spacing;
  along_ = 0.0;
}

LaneState LaneEstimator::state() const {
  LaneState s;
  s.valid = valid_;
  if (!valid_) return s;
  s.centre = x_[0];
  s.angle = x_[1];
  s.centre_sigma = std::sqrt(std::max(p_[0][0], 0.0));
  s.angle_sigma = std::sqrt(std::max(p_[1][1], 0.0));
  s.along = along_;
  s.unobserved = unobserved_;
  return s;
}

}  // namespace engrais::navigation
