#include "engrais/navigation/drive_guard.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace engrais::navigation {

void validate(const DriveGuardParams& p) {
  obstacle::validate(p.gate);
  if (!(p.lidar_timeout >= 0.0 && std::isfinite(p.lidar_timeout)))
    throw std::invalid_argument("drive guard: lidar_timeout must be >= 0 (s)");
  if (!(p.single_lidar_speed > 0.0 && p.single_lidar_speed <= 1.0))
    throw std::invalid_argument("drive guard: single_lidar_speed must be in (0, 1]");
  if (!(p.battery_min_percent >= 0.0 && p.battery_min_percent < 100.0))
    throw std::invalid_argument("drive guard: battery_min_percent must be in [0, 100)");
}

DriveGuard::DriveGuard(DriveGuardParams params) : params_(params), gate_(params.gate) {
  validate(params_);
}

void DriveGuard::corridor(double time, int direction, const obstacle::CorridorReport& report) {
  gate_.observe(time, direction, report);
}

void DriveGuard::lines(double time, LidarId lidar) {
  last_lines_[static_cast<std::size_t>(lidar)] = time;
}

void DriveGuard::battery(double, const std::string& wheel, double percent) {
  if (!std::isfinite(percent) || params_.battery_min_percent <= 0.0) return;
  if (percent < params_.battery_min_percent) {
    char text[160];
    std::snprintf(text, sizeof text, "battery low: %.1f %% (%s wheel) below %.1f %%; stopped",
                  percent, wheel.c_str(), params_.battery_min_percent);
    battery_low_[wheel] = text;
  } else {
    battery_low_.erase(wheel);
  }
}

std::optional<LidarId> DriveGuard::lost_lidar(double time) const {
  if (params_.lidar_timeout <= 0.0) return std::nullopt;
  const auto silent = [&](std::size_t i) {
    const double since = last_lines_[i] ? *last_lines_[i] : start_.value_or(time);
    return time - since > params_.lidar_timeout;
  };
  const bool front = silent(0), back = silent(1);
  if (front == back) return std::nullopt;  // both: the silence guard's business
  return front ? LidarId::Front : LidarId::Back;
}

GuardVerdict DriveGuard::apply(double time, const WheelCommand& command, const std::string& stop) {
  if (!start_) start_ = time;
  GuardVerdict v;
  v.command = command;
  const auto halt = [&](const std::string& why) {
    v.command = {};
    if (v.reason.empty()) v.reason = why;
  };

  if (!stop.empty()) {
    halt(stop);
    if (stop != last_stop_) v.warnings.push_back("navigation stopped: " + stop);
  } else if (!last_stop_.empty()) {
    v.notices.push_back("navigation released (" + last_stop_ + " is over)");
  }
  last_stop_ = stop;

  if (!battery_low_.empty()) {
    const std::string& why = battery_low_.begin()->second;
    halt(why);
    if (!battery_said_) v.warnings.push_back(why);
    battery_said_ = true;
  } else if (battery_said_) {
    battery_said_ = false;
    v.notices.push_back("battery above its threshold again");
  }

  if (params_.obstacle_stop) {
    const double speed = 0.5 * (command.left + command.right);
    const int direction = speed > 1e-3 ? +1 : speed < -1e-3 ? -1 : 0;
    const std::string held = gate_.hold(time, direction);
    if (!held.empty()) {
      halt(held);
      // The first sighting of each stop is worth a line; its countdown is not.
      const std::string what = held.substr(0, held.find(';'));
      if (last_obstacle_.empty()) v.warnings.push_back(what + ": robot stopped");
      last_obstacle_ = what;
    } else if (!last_obstacle_.empty() && direction != 0) {
      v.notices.push_back("corridor clear: " + last_obstacle_ + " gone, moving on");
      last_obstacle_.clear();
    }
  }

  const auto lost = lost_lidar(time);
  if (lost) {
    const char* name = *lost == LidarId::Front ? "front" : "back";
    const char* other = *lost == LidarId::Front ? "back" : "front";
    char text[200];
    std::snprintf(text, sizeof text,
                  "%s lidar lost (no line set for more than %.2f s): continuing on the %s lidar "
                  "at %.0f %% speed",
                  name, params_.lidar_timeout, other, 100.0 * params_.single_lidar_speed);
    if (lost_said_ != lost) v.warnings.push_back(text);
    v.command.left *= params_.single_lidar_speed;
    v.command.right *= params_.single_lidar_speed;
    if (v.reason.empty()) v.reason = text;
  } else if (lost_said_) {
    v.notices.push_back(std::string(*lost_said_ == LidarId::Front ? "front" : "back") +
                        " lidar back: both lidars in use again");
  }
  lost_said_ = lost;
  return v;
}

}  // namespace engrais::navigation
