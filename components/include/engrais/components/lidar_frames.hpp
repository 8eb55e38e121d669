// The robot's two lidars told apart by the frame id in their messages' headers rather than by
// the port a message arrives on, as a ROS 2 node places data by its frame: a scan, point set or
// line set is placed at the mount of the lidar whose frame it names. Data in a frame of no lidar
// of the robot cannot be placed and is dropped; data on the other lidar's port is placed by its
// frame, and the mix-up (the graph's wiring or a driver's frame_id) is warned about.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "engrais/composition/repeat_limited_log.hpp"

namespace engrais::components {

class LidarFrames {
 public:
  static constexpr std::size_t kFront = 0;
  static constexpr std::size_t kBack = 1;

  // The frame ids of the front and the back lidar (distinct); warnings go to `logger`, each
  // repeat of one within a minute counted rather than written.
  LidarFrames(std::string front_frame, std::string back_frame, const composition::Logger& logger,
              const composition::Clock& clock);

  // kFront or kBack: the lidar whose frame `frame_id` is; none (with a warning) for a frame of no
  // lidar. `port_lidar` is the lidar whose port `port` the data came on, for the warnings.
  std::optional<std::size_t> lidar_of(const std::string& frame_id, std::size_t port_lidar,
                                      std::string_view port);
  // Writes the counts of repeated warnings whose minute is over.
  void flush() { log_.flush(); }

 private:
  std::array<std::string, 2> frames_;
  composition::RepeatLimitedLog log_;
};

}  // namespace engrais::components
