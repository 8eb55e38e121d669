#include "engrais/navigation/lane_filter.hpp"

#include <cmath>
#include <stdexcept>

namespace engrais::navigation {

LaneFilter::LaneFilter(LaneFilterParams params) : params_(params) {
  const auto gain = [](double g) { return g > 0.0 && g <= 1.0; };
  if (!gain(params_.offset_gain) || !gain(params_.angle_gain) || !(params_.offset_gate > 0.0) ||
      !(params_.angle_gate > 0.0) || params_.max_rejects < 0 || !(params_.wheel_separation > 0.0) ||
      !(params_.restart_min_information >= 0.0))
    throw std::invalid_argument(
        "lane filter: gains must be in (0, 1], gates and wheel_separation > 0, max_rejects >= 0, "
        "restart_min_information >= 0");
}

void LaneFilter::reset() {
  est_.reset();
  rejects_ = 0;
  information_ = 0.0;
}

void LaneFilter::predict(const WheelCommand& command, double dt) {
  if (!est_ || !(dt > 0.0) || !std::isfinite(command.left) || !std::isfinite(command.right)) return;
  const double v = 0.5 * (command.left + command.right);
  const double w = (command.right - command.left) / params_.wheel_separation;
  // Midpoint angle over the period for the translation.
  const double mid = est_->angle - 0.5 * w * dt;
  est_->centre += v * dt * std::sin(mid);
  est_->angle -= w * dt;
}

std::optional<LaneEstimate> LaneFilter::update(const std::optional<double>& centre,
                                               const std::optional<double>& angle,
                                               double information) {
  const bool has_c = centre && std::isfinite(*centre);
  const bool has_a = angle && std::isfinite(*angle);
  const bool has_info = std::isfinite(information) && information > 0.0;
  const auto remember = [&] {
    if (has_info)
      information_ = information_ > 0.0
                         ? information_ + params_.offset_gain * (information - information_)
                         : information;
  };
  if (!params_.enabled) {
    if (has_c && has_a) return LaneEstimate{*centre, *angle};
    return std::nullopt;
  }
  if (!est_) {
    if (!has_c || !has_a) return std::nullopt;
    est_ = LaneEstimate{*centre, *angle};
    rejects_ = 0;
    information_ = 0.0;
    remember();
    return est_;
  }
  const bool c_ok = has_c && std::abs(*centre - est_->centre) <= params_.offset_gate;
  const bool a_ok = has_a && std::abs(*angle - est_->angle) <= params_.angle_gate;
  if ((has_c && !c_ok) || (has_a && !a_ok)) {
    const bool weak = has_info && information_ > 0.0 &&
                      information < params_.restart_min_information * information_;
    if (!weak && ++rejects_ > params_.max_rejects && has_c && has_a) {
      est_ = LaneEstimate{*centre, *angle};
      rejects_ = 0;
      information_ = 0.0;
      remember();
    }
    // Keep the accepted part only when both are consistent: a wrong row biases both.
    return est_;
  }
  rejects_ = 0;
  remember();
  if (c_ok) est_->centre += params_.offset_gain * (*centre - est_->centre);
  if (a_ok) est_->angle += params_.angle_gain * (*angle - est_->angle);
  return est_;
}

}  // namespace engrais::navigation
