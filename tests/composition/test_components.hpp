// Components that exist only for the composition tests (registered in test_components.cpp).
#pragma once

#include <string>
#include <vector>

#include "engrais/composition/component.hpp"

namespace engrais::composition::testing {

// Reads lidar.range (default 10) from a nested parameter block.
class NestedLidar final : public Component {
 public:
  explicit NestedLidar(Context& context);
  double range() const { return range_; }

 private:
  double range_ = 0;
};

// Reads track and lidar.x (default 0, less than 5), which the graph's robot section fills (its
// track and lidars.front.x) when the block does not give them.
class Wheeled final : public Component {
 public:
  explicit Wheeled(Context& context);
  double track() const { return track_; }
  double lidar_x() const { return lidar_x_; }

 private:
  double track_ = 0;
  double lidar_x_ = 0;
};

// Graph text of a small file, numbered from line 1, for error-location assertions.
std::string lines(const std::vector<std::string>& rows);

}  // namespace engrais::composition::testing
