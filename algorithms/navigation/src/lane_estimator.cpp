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
      !non_negative(params_.restart_min_information) || !positive(params_.restart_max_angle) ||
      !positive(params_.correct_max_angle))
    throw std::invalid_argument(
        "lane estimator: noises must be >= 0, row_scatter, minimum sigmas and gate > 0, "
        "max_rejects and restart_min_information >= 0, restart_max_angle and correct_max_angle > "
        "0");
  reset();
}

void LaneEstimator::reset() {
  valid_ = false;
  belief_ = Belief{};
  challenged_ = false;
  challenger_ = Belief{};
  along_ = unobserved_ = 0.0;
  rejects_ = 0;
  information_ = 0.0;
  last_distance_ = std::numeric_limits<double>::quiet_NaN();
}

double LaneEstimator::predict(Belief& b, const Motion& m) const {
  if (!m.valid) {
    b.p[0][0] += params_.unknown_motion_offset * params_.unknown_motion_offset;
    b.p[1][1] += params_.unknown_motion_angle * params_.unknown_motion_angle;
    return 0.0;
  }
  // Jacobian of c' with respect to alpha; c' does not depend on c otherwise than 1:1.
  const double j = std::cos(b.x[1]) * m.dx + std::sin(b.x[1]) * m.dy;
  b.x[0] = offset_after(b.x[0], b.x[1], m);
  b.x[1] -= m.dyaw;
  // P' = F P F^T + Q with F = [[1, j], [0, 1]].
  const double p00 = b.p[0][0] + 2.0 * j * b.p[0][1] + j * j * b.p[1][1];
  const double p01 = b.p[0][1] + j * b.p[1][1];
  b.p[0][0] = p00;
  b.p[0][1] = b.p[1][0] = p01;
  const double d = m.distance, turn = std::abs(m.dyaw);
  b.p[0][0] += params_.offset_noise * params_.offset_noise * d;
  b.p[1][1] += params_.angle_noise * params_.angle_noise * d +
               params_.spin_noise * params_.spin_noise * turn;
  return j;
}

void LaneEstimator::predict(const Motion& m) {
  if (!valid_) return;
  const double along = predict(belief_, m);
  if (challenged_) predict(challenger_, m);
  if (m.valid) {
    along_ += along;
    unobserved_ += m.distance;
  }
}

namespace {

// The innovation nu and S^-1 over the measured components only (an unmeasured component gets an
// identity row and a zero innovation, so it contributes nothing); false when S is singular.
template <class B, class Z>
bool innovation(const B& b, const Z& z, double nu[2], double si[2][2]) {
  nu[0] = z.has_c ? z.c - b.x[0] : 0.0;
  nu[1] = z.has_a ? z.a - b.x[1] : 0.0;
  double s[2][2] = {{b.p[0][0] + z.rc, b.p[0][1]}, {b.p[1][0], b.p[1][1] + z.ra}};
  if (!z.has_c) s[0][0] = 1.0, s[0][1] = s[1][0] = 0.0;
  if (!z.has_a) s[1][1] = 1.0, s[0][1] = s[1][0] = 0.0;
  const double det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
  if (!(det > 0.0)) return false;
  si[0][0] = s[1][1] / det;
  si[0][1] = -s[0][1] / det;
  si[1][0] = -s[1][0] / det;
  si[1][1] = s[0][0] / det;
  return true;
}

}  // namespace

double LaneEstimator::distance(const Belief& b, const Measurement& z) {
  double nu[2], si[2][2];
  if (!innovation(b, z, nu, si)) return std::numeric_limits<double>::quiet_NaN();
  return nu[0] * (si[0][0] * nu[0] + si[0][1] * nu[1]) +
         nu[1] * (si[1][0] * nu[0] + si[1][1] * nu[1]);
}

void LaneEstimator::update(Belief& b, const Measurement& z) {
  double nu[2], si[2][2];
  if (!innovation(b, z, nu, si)) return;
  // K = P H^T S^-1 with H selecting the measured components (S^-1 zeroed where unmeasured).
  const double sm[2][2] = {{z.has_c ? si[0][0] : 0.0, (z.has_c && z.has_a) ? si[0][1] : 0.0},
                           {(z.has_c && z.has_a) ? si[1][0] : 0.0, z.has_a ? si[1][1] : 0.0}};
  double k[2][2];
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) k[r][c] = b.p[r][0] * sm[0][c] + b.p[r][1] * sm[1][c];
  b.x[0] += k[0][0] * nu[0] + k[0][1] * nu[1];
  b.x[1] += k[1][0] * nu[0] + k[1][1] * nu[1];
  // P = (I - K H) P; H = I on the measured components.
  const double h[2] = {z.has_c ? 1.0 : 0.0, z.has_a ? 1.0 : 0.0};
  const double ikh[2][2] = {{1.0 - k[0][0] * h[0], -k[0][1] * h[1]},
                            {-k[1][0] * h[0], 1.0 - k[1][1] * h[1]}};
  double np[2][2];
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) np[r][c] = ikh[r][0] * b.p[0][c] + ikh[r][1] * b.p[1][c];
  b.p[0][0] = np[0][0];
  b.p[1][1] = np[1][1];
  b.p[0][1] = b.p[1][0] = 0.5 * (np[0][1] + np[1][0]);
}

LaneEstimator::Belief LaneEstimator::start_from(const Measurement& z) {
  Belief b;
  // A missing half starts uncertain enough for any later measurement to settle it.
  b.x[0] = z.has_c ? z.c : 0.0;
  b.x[1] = z.has_a ? z.a : 0.0;
  b.p[0][0] = z.has_c ? z.rc : 1.0;
  b.p[1][1] = z.has_a ? z.ra : 1.0;
  return b;
}

LaneUpdate LaneEstimator::correct(const std::optional<double>& centre,
                                  const std::optional<double>& angle, double offset_information,
                                  double slope_information) {
  Measurement z;
  z.has_c = centre && std::isfinite(*centre) && offset_information > 0.0;
  z.has_a = angle && std::isfinite(*angle) && slope_information > 0.0;
  if (!z.has_c && !z.has_a) return LaneUpdate::None;
  const double s2 = params_.row_scatter * params_.row_scatter;
  if (z.has_c) {
    z.c = *centre;
    z.rc = std::max(s2 / offset_information, params_.min_offset_sigma * params_.min_offset_sigma);
  }
  // A least-squares slope over n points spread on a length L has variance 12 s^2 / (n L^2).
  if (z.has_a) {
    z.a = *angle;
    z.ra =
        std::max(12.0 * s2 / slope_information, params_.min_angle_sigma * params_.min_angle_sigma);
  }
  const auto start = [&](const Belief& b) {
    valid_ = true;
    belief_ = b;
    challenged_ = false;
    unobserved_ = 0.0;
    rejects_ = 0;
    information_ = z.has_c ? offset_information : 0.0;
  };
  if (!valid_) {
    if (!z.has_c || !z.has_a) return LaneUpdate::None;  // the first estimate needs both
    start(start_from(z));
    last_distance_ = 0.0;
    return LaneUpdate::Started;
  }
  if (std::abs(belief_.x[1]) > params_.correct_max_angle) {
    last_distance_ = std::numeric_limits<double>::quiet_NaN();
    return LaneUpdate::None;
  }
  const double d2 = distance(belief_, z);
  last_distance_ = d2;
  if (std::isnan(d2)) return LaneUpdate::None;
  if (!(d2 <= params_.gate)) {
    const bool weak = z.has_c && information_ > 0.0 &&
                      offset_information < params_.restart_min_information * information_;
    if (weak || !z.has_c || !z.has_a) return LaneUpdate::Rejected;
    // Does it agree with the rejected ones before it?
    if (challenged_ && distance(challenger_, z) <= params_.gate) {
      update(challenger_, z);
      ++rejects_;
    } else {
      challenger_ = start_from(z);
      challenged_ = true;
      rejects_ = 1;
    }
    // Both must face along the rows: the estimate's angle comes from the odometry through a
    // headland turn, so a steep one says the robot is still turning, however level the
    // challenging line (a weed streak in the headland, seen across the turn's diagonal leg).
    if (rejects_ > params_.max_rejects && std::abs(challenger_.x[1]) <= params_.restart_max_angle &&
        std::abs(belief_.x[1]) <= params_.restart_max_angle) {
      start(challenger_);
      return LaneUpdate::Restarted;
    }
    return LaneUpdate::Rejected;
  }
  rejects_ = 0;
  challenged_ = false;
  update(belief_, z);
  if (z.has_c) {
    unobserved_ = 0.0;
    information_ = information_ > 0.0 ? information_ + 0.35 * (offset_information - information_)
                                      : offset_information;
  }
  return LaneUpdate::Accepted;
}

void LaneEstimator::shift_lanes(int lanes, double row_spacing) {
  if (!valid_ || lanes == 0 || !(row_spacing > 0.0)) return;
  belief_.x[0] += static_cast<double>(lanes) * row_spacing;
  if (challenged_) challenger_.x[0] += static_cast<double>(lanes) * row_spacing;
  along_ = 0.0;
}

LaneState LaneEstimator::state() const {
  LaneState s;
  s.valid = valid_;
  if (!valid_) return s;
  s.centre = belief_.x[0];
  s.angle = belief_.x[1];
  s.centre_sigma = std::sqrt(std::max(belief_.p[0][0], 0.0));
  s.angle_sigma = std::sqrt(std::max(belief_.p[1][1], 0.0));
  s.along = along_;
  s.unobserved = unobserved_;
  return s;
}

}  // namespace engrais::navigation
