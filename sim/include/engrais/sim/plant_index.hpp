// Spatial index over a field's plants for the lidar and the crush check.
#pragma once

#include <memory>
#include <vector>

#include "engrais/sim/field.hpp"

namespace engrais::sim {

// Immutable after construction; query() is const and allocation-free once `out` has grown, so
// one index can serve several lidars (each with its own output buffer).
class PlantIndex {
 public:
  explicit PlantIndex(const Field& field);
  ~PlantIndex();
  PlantIndex(PlantIndex&&) noexcept;
  PlantIndex& operator=(PlantIndex&&) noexcept;

  // Indices (into plants()) of every plant whose stem circle may reach within `radius` of
  // (x, y); a superset (axis-aligned box), callers do the exact test.
  void query(double x, double y, double radius, std::vector<std::size_t>& out) const;

  const std::vector<Plant>& plants() const { return plants_; }
  double max_plant_radius() const { return max_radius_; }

 private:
  struct Tree;
  std::vector<Plant> plants_;
  double max_radius_ = 0.0;
  std::unique_ptr<Tree> tree_;
};

}  // namespace engrais::sim
