#include "engrais/sim/plant_index.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <iterator>
#include <utility>

namespace engrais::sim {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BoxPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using Entry = std::pair<BoxPoint, std::size_t>;

// Boost.Geometry's packed R-tree (bulk-loaded from the whole plant list) answers the box query a
// lidar needs in a few hundred nanoseconds for a 434-plant field, so no hand-written grid.
struct PlantIndex::Tree {
  bgi::rtree<Entry, bgi::quadratic<16>> rtree;
};

PlantIndex::PlantIndex(const Field& field)
    : plants_(field.plants), tree_(std::make_unique<Tree>()) {
  std::vector<Entry> entries;
  entries.reserve(plants_.size());
  for (std::size_t i = 0; i < plants_.size(); ++i) {
    entries.emplace_back(BoxPoint(plants_[i].x, plants_[i].y), i);
    max_radius_ = std::max(max_radius_, plants_[i].radius);
  }
  tree_->rtree = bgi::rtree<Entry, bgi::quadratic<16>>(entries.begin(), entries.end());
}

PlantIndex::~PlantIndex() = default;
PlantIndex::PlantIndex(PlantIndex&&) noexcept = default;
PlantIndex& PlantIndex::operator=(PlantIndex&&) noexcept = default;

namespace {
// Appends only the plant index, so the caller's vector of size_t needs no temporary pairs.
struct IndexAppender {
  using iterator_category = std::output_iterator_tag;
  using value_type = void;
  using difference_type = std::ptrdiff_t;
  using pointer = void;
  using reference = void;
  std::vector<std::size_t>* out;
  IndexAppender& operator=(const Entry& e) {
    out->push_back(e.second);
    return *this;
  }
  IndexAppender& operator*() { return *this; }
  IndexAppender& operator++() { return *this; }
  IndexAppender operator++(int) { return *this; }
};
}  // namespace

void PlantIndex::query(double x, double y, double radius, std::vector<std::size_t>& out) const {
  out.clear();
  const double r = radius + max_radius_;
  const bg::model::box<BoxPoint> box(BoxPoint(x - r, y - r), BoxPoint(x + r, y + r));
  tree_->rtree.query(bgi::intersects(box), IndexAppender{&out});
}

}  // namespace engrais::sim
