#include "engrais/obstacle/corridor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "engrais/geometry/row_neighbour.hpp"

namespace engrais::obstacle {

void validate(const CorridorParams& p) {
  const auto bad = [](const char* what) {
    throw std::invalid_argument(std::string("corridor: ") + what);
  };
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(p.half_width)) bad("half_width must be positive (m)");
  if (!(p.body_end >= 0.0 && std::isfinite(p.body_end))) bad("body_end must be >= 0 (m)");
  if (!positive(p.range)) bad("range must be positive (m)");
  if (!positive(p.cluster_gap)) bad("cluster_gap must be positive (m)");
  if (p.max_missing < 0) bad("max_missing must be >= 0");
  if (p.min_points < 1) bad("min_points must be >= 1");
  if (!positive(p.depth_step)) bad("depth_step must be positive (m)");
  if (!positive(p.stem_width)) bad("stem_width must be positive (m)");
  if (!(p.leg_min_width >= 0.0) || !(p.leg_max_width > p.leg_min_width) ||
      !std::isfinite(p.leg_max_width))
    bad("leg widths: 0 <= leg_min_width < leg_max_width");
  if (!positive(p.leg_pair_distance)) bad("leg_pair_distance must be positive (m)");
  if (!(p.wheel_outer >= 0.0 && p.wheel_outer <= p.half_width))
    bad("wheel_outer must be within 0..half_width (m)");
  if (!(p.min_row_gap >= 0.0) || !(p.row_gap > p.min_row_gap) || !std::isfinite(p.row_gap))
    bad("row gaps: 0 <= min_row_gap < row_gap");
  if (!(p.row_angle >= 0.0 && p.row_angle < M_PI / 2)) bad("row_angle must be within 0..pi/2");
}

namespace {

bool inside(const geometry::Point2& q, int direction, const CorridorParams& p) {
  if (!std::isfinite(q.x) || !std::isfinite(q.y)) return false;
  const double along = direction * q.x - p.body_end;
  return along >= 0.0 && along <= p.range && std::abs(q.y) <= p.half_width;
}

double median(std::vector<double>& values) {
  const auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// Whether the run of returns parts into two stems one behind the other (CorridorParams::
// depth_step). `across` and `range` are each return's position across the beams and range.
bool two_stems(const std::vector<double>& across, const std::vector<double>& range,
               double footprint, const CorridorParams& p) {
  const std::size_t n = across.size(), least = static_cast<std::size_t>(p.min_points);
  const auto width = [&](std::size_t from, std::size_t to) {
    const auto [lo, hi] = std::minmax_element(across.begin() + static_cast<long>(from),
                                              across.begin() + static_cast<long>(to));
    return *hi - *lo + footprint;
  };
  std::vector<double> part;
  const auto median_range = [&](std::size_t from, std::size_t to) {
    part.assign(range.begin() + static_cast<long>(from), range.begin() + static_cast<long>(to));
    return median(part);
  };
  for (std::size_t k = least; k + least <= n; ++k)
    if (width(0, k) < p.leg_min_width && width(k, n) < p.leg_min_width &&
        std::abs(median_range(0, k) - median_range(k, n)) > p.depth_step)
      return true;
  return false;
}

Blob measure(const std::vector<geometry::Point2>& members, geometry::Point2 sensor, int direction,
             const CorridorParams& p, double beam_increment, std::size_t first, std::size_t last) {
  geometry::Point2 mean{0.0, 0.0};
  for (const auto& q : members) mean.x += q.x, mean.y += q.y;
  const auto n = static_cast<double>(members.size());
  mean.x /= n, mean.y /= n;
  // Across the beams: perpendicular to the line of sight to the blob.
  double ux = mean.x - sensor.x, uy = mean.y - sensor.y;
  const double norm = std::hypot(ux, uy);
  if (norm > 0.0) ux /= norm, uy /= norm;
  double lo = 1e300, hi = -1e300, nearest = 1e300, range = 1e300;
  std::vector<double> acrosses, ranges;
  acrosses.reserve(members.size()), ranges.reserve(members.size());
  for (const auto& q : members) {
    acrosses.push_back(-uy * (q.x - sensor.x) + ux * (q.y - sensor.y));
    ranges.push_back(std::hypot(q.x - sensor.x, q.y - sensor.y));
    lo = std::min(lo, acrosses.back()), hi = std::max(hi, acrosses.back());
    nearest = std::min(nearest, direction * q.x - p.body_end);
    range = std::min(range, ranges.back());
  }
  // Half a beam's footprint: the outermost returns lie on average that far inside the thing's
  // edges, and a stem (4 cm) still measures under 5 cm out to the corridor's end.
  const double footprint = 0.5 * std::abs(beam_increment) * norm;
  Blob b;
  b.distance = nearest;
  b.width = hi - lo + footprint;
  b.stems = b.width > p.stem_width && two_stems(acrosses, ranges, footprint, p);
  b.lateral = mean.y;
  b.centre = mean;
  b.points = members.size();
  b.first_beam = first, b.last_beam = last;
  b.range = range;
  b.inner = std::abs(mean.y) - 0.5 * b.width;  // across the robot; on a row, see below
  return b;
}

// Some return outside the blob's beams stands min_row_gap..row_gap from its centre along the
// rows (to within row_angle): the next plant of a row, when it is one. Returns outside the
// corridor count (the row goes on beside it).
bool on_a_row(const std::vector<geometry::Point2>& points, const Blob& b, double rows,
              const CorridorParams& p) {
  return geometry::has_row_neighbour(
      points, b.centre, rows, {p.min_row_gap, p.row_gap, p.row_angle},
      [&](std::size_t i) { return i >= b.first_beam && i <= b.last_beam; });
}

// Which blobs are a row's plants (CorridorParams). Their inner edge is measured across the rows:
// a robot turned to them steers back along them, and the rows ahead then cross its straight
// corridor without ever being in its way.
void mark_row_plants(const std::vector<geometry::Point2>& points, int direction, double rows,
                     const CorridorParams& p, std::vector<Blob>& blobs) {
  const double cs = std::cos(rows), sn = std::sin(rows);
  std::vector<double> across;
  for (Blob& b : blobs) {
    if (!on_a_row(points, b, rows, p)) continue;
    // The blob's inner edge: the first quartile of its returns' distances from the centre line.
    // Not the least, which is the range noise's tail; not its centre less half its width, which
    // for a row's plants seen one behind the other is their extent along the row.
    across.clear();
    for (std::size_t i = b.first_beam; i <= b.last_beam && i < points.size(); ++i)
      if (inside(points[i], direction, p))
        across.push_back(std::abs(-sn * points[i].x + cs * points[i].y));
    if (across.empty()) continue;
    const auto quartile = across.begin() + static_cast<long>(across.size() / 4);
    std::nth_element(across.begin(), quartile, across.end());
    b.inner = *quartile;
    b.row_plant = b.inner >= p.wheel_outer;
  }
}

}  // namespace

std::vector<Blob> corridor_blobs(const std::vector<geometry::Point2>& points,
                                 geometry::Point2 sensor, int direction, const CorridorParams& p,
                                 double beam_increment, double row_direction,
                                 const std::vector<geometry::Point2>& previous) {
  const auto range = [&](const geometry::Point2& q) {
    return std::hypot(q.x - sensor.x, q.y - sensor.y);
  };
  const bool has_previous = previous.size() == points.size();
  std::vector<Blob> blobs;
  std::vector<geometry::Point2> members;
  std::size_t first = 0, last = 0;
  int missing = 0;
  const auto close = [&] {
    if (static_cast<int>(members.size()) >= p.min_points)
      blobs.push_back(measure(members, sensor, direction, p, beam_increment, first, last));
    members.clear();
    missing = 0;
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& q = points[i];
    if (!inside(q, direction, p)) {
      // A beam without a return (or one outside the corridor) may sit inside a blob, where the
      // previous scan's same beam hit it (CorridorParams::max_missing).
      if (members.empty()) continue;
      const bool hit_before =
          !has_previous || (std::isfinite(previous[i].x) && std::isfinite(previous[i].y) &&
                            std::abs(range(previous[i]) - range(members.back())) <= p.cluster_gap);
      if (++missing > p.max_missing || !hit_before) close();
      continue;
    }
    if (!members.empty() &&
        std::hypot(q.x - members.back().x, q.y - members.back().y) > p.cluster_gap)
      close();
    if (members.empty()) first = i;
    members.push_back(q);
    last = i;
    missing = 0;
  }
  close();
  mark_row_plants(points, direction, row_direction, p, blobs);
  return blobs;
}

namespace {

// Whether two blobs are one thing cut in two, which legs are not: a return between their beams
// lies nearer the sensor than both (something in front cuts it), or at their depth (its surface
// goes on between them, outside the corridor: a box's face straddling the corridor's end, where
// range noise takes some returns beyond it), or the beams between are a few without a return
// (dropped returns; a leg's gap to the other, 8 cm, spans at least four beams out to the
// corridor's end). Between legs the beams see past both, or return nothing.
bool one_thing_cut(const std::vector<geometry::Point2>& points, geometry::Point2 sensor,
                   const Blob& a, const Blob& b, const CorridorParams& p) {
  const std::size_t from = std::min(a.last_beam, b.last_beam);
  const std::size_t to = std::max(a.first_beam, b.first_beam);
  const double farthest = std::max(a.range, b.range);
  bool any_return = false;
  for (std::size_t i = from + 1; i < to && i < points.size(); ++i) {
    const auto& q = points[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
    any_return = true;
    if (std::hypot(q.x - sensor.x, q.y - sensor.y) < farthest + p.cluster_gap) return true;
  }
  return !any_return && to - from <= static_cast<std::size_t>(p.max_missing) + 3;
}

}  // namespace

CorridorReport check_corridor(const std::vector<geometry::Point2>& points, geometry::Point2 sensor,
                              int direction, const CorridorParams& p, double beam_increment,
                              double row_direction, const std::vector<geometry::Point2>& previous) {
  const std::vector<Blob> blobs =
      corridor_blobs(points, sensor, direction, p, beam_increment, row_direction, previous);
  CorridorReport r;
  r.blobs = blobs.size();
  char text[96];
  // A person is named as one even where a leg alone already reads as an object.
  const auto take = [&](const Blob& b, double distance, double width, const char* what,
                        bool person = false) {
    if (person ? distance > r.distance : distance >= r.distance) return;
    r.blocked = true;
    r.distance = distance;
    r.width = width;
    r.lateral = b.lateral;
    r.what = what;
  };
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    const Blob& b = blobs[i];
    if (b.row_plant || b.stems) continue;
    if (b.width > p.stem_width) {
      std::snprintf(text, sizeof text, "object %.2f m wide", b.width);
      take(b, b.distance, b.width, text);
    }
    const auto leg = [&](const Blob& x) {
      return x.width >= p.leg_min_width && x.width <= p.leg_max_width;
    };
    if (!leg(b)) continue;
    for (std::size_t j = i + 1; j < blobs.size(); ++j) {
      const Blob& c = blobs[j];
      if (c.row_plant || c.stems || !leg(c) ||
          std::abs(b.lateral - c.lateral) > p.leg_pair_distance ||
          std::abs(b.distance - c.distance) > p.leg_pair_distance ||
          one_thing_cut(points, sensor, b, c, p))
        continue;
      Blob pair = b;
      pair.lateral = 0.5 * (b.lateral + c.lateral);
      take(pair, std::min(b.distance, c.distance),
           std::abs(b.lateral - c.lateral) + 0.5 * (b.width + c.width), "person (two legs)", true);
    }
  }
  return r;
}

}  // namespace engrais::obstacle
