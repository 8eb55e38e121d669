#include "engrais/components/lidar_frames.hpp"

#include <chrono>
#include <stdexcept>

namespace engrais::components {

namespace {

const char* lidar_name(std::size_t lidar) {
  return lidar == LidarFrames::kFront ? "front" : "back";
}

}  // namespace

LidarFrames::LidarFrames(std::string front_frame, std::string back_frame,
                         const composition::Logger& logger, const composition::Clock& clock)
    : frames_{std::move(front_frame), std::move(back_frame)},
      log_(logger, clock, std::chrono::seconds(60)) {
  if (frames_[kFront] == frames_[kBack])
    throw std::invalid_argument("the front and the back lidar have one frame id, '" +
                                frames_[kFront] + "': give each its own (lidars.*.frame_id)");
}

std::optional<std::size_t> LidarFrames::lidar_of(const std::string& frame_id,
                                                 std::size_t port_lidar, std::string_view port) {
  for (std::size_t lidar : {kFront, kBack}) {
    if (frame_id != frames_[lidar]) continue;
    if (lidar != port_lidar)
      log_.warn(std::string("data of frame '") + frame_id + "' on " + std::string(port) + ", the " +
                lidar_name(port_lidar) + " lidar's port: placed at the " + lidar_name(lidar) +
                " lidar's mount, whose frame it is");
    return lidar;
  }
  log_.warn(std::string("dropped data of frame '") + frame_id + "' on " + std::string(port) +
            ": no lidar of the robot has that frame (front: '" + frames_[kFront] + "', back: '" +
            frames_[kBack] + "')");
  return std::nullopt;
}

}  // namespace engrais::components
