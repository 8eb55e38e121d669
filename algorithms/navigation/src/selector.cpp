#include "engrais/navigation/selector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engrais/navigation/control_inputs.hpp"
#include "engrais/navigation/fusion.hpp"

namespace engrais::navigation {

namespace {

double perpendicular(double slope) {
  return std::sqrt(slope * slope + 1.0);
}

// Weighted median of (value, weight) pairs; `v` must not be empty.
double weighted_median(std::vector<std::pair<double, double>> v) {
  std::sort(v.begin(), v.end());
  double total = 0.0;
  for (const auto& p : v) total += p.second;
  double acc = 0.0;
  for (const auto& p : v) {
    acc += p.second;
    if (acc >= 0.5 * total) return p.first;
  }
  return v.back().first;
}

}  // namespace

Selector::Selector(SelectorParams params) : params_(params) {
  if (params_.num_lines < 2 || params_.num_lines % 2 != 0)
    throw std::invalid_argument("selector: num_lines must be even and >= 2, got " +
                                std::to_string(params_.num_lines));
  if (params_.init_samples == 0) throw std::invalid_argument("selector: init_samples must be > 0");
  if (!(params_.hold_distance > 0.0) || !(params_.hold_turn > 0.0))
    throw std::invalid_argument("selector: hold_distance and hold_turn must be positive");
  if (!(params_.min_row_spacing > 0.0) || !(params_.max_row_spacing > params_.min_row_spacing))
    throw std::invalid_argument("selector: need 0 < min_row_spacing < max_row_spacing");
  if (!(params_.init_min_support >= 0.0 && params_.init_min_support <= 1.0))
    throw std::invalid_argument("selector: init_min_support must be in [0, 1]");
  if (!(params_.init_interior_band > 0.0 && params_.init_interior_band < 1.0) ||
      !(params_.init_interior_ratio >= 0.0 && std::isfinite(params_.init_interior_ratio)) ||
      !(params_.init_interior_contrast >= 0.0 && std::isfinite(params_.init_interior_contrast)))
    throw std::invalid_argument(
        "selector: need 0 < init_interior_band < 1 m, init_interior_ratio >= 0 and "
        "init_interior_contrast >= 0");
  if (!(params_.delta_start > 0.0) || !(params_.delta_step > 0.0) ||
      params_.delta_max < params_.delta_start)
    throw std::invalid_argument("selector: delta_start/delta_step/delta_max inconsistent");
  reset();
}

void Selector::reset() {
  sel_ = Selection{};
  sel_.lines.assign(params_.num_lines, SelectedLine{});
  init_slopes_.clear();
  init_spacings_.clear();
  init_note_ = "no line yet";
  spacing_info_ = 0.0;
  spacing_weighted_ = 0.0;
  last_centre_.reset();
  last_angle_.reset();
  jump_cycles_ = 0;
  motion_known_ = false;
  unmatched_distance_ = 0.0;
  unmatched_turn_ = 0.0;
}

const Selection& Selector::update(const geometry::LineList& candidates, const Motion& motion,
                                  const geometry::PointSet& points) {
  motion_known_ = motion.valid;
  if (sel_.status == TrackStatus::Initialising) {
    initialise(candidates, points);
    sel_.note = init_note_;
  } else {
    if (motion.valid) apply_motion(motion);
    track(candidates);
  }
  return sel_;
}

void Selector::apply_motion(const Motion& m) {
  // The frame left behind, seen from the one reached: rotate by -dyaw after moving back by
  // the translation.
  const double c = std::cos(m.dyaw), s = std::sin(m.dyaw);
  const geometry::Pose2 back{-(c * m.dx + s * m.dy), -(-s * m.dx + c * m.dy), -m.dyaw};
  for (auto& slot : sel_.lines) {
    geometry::Line moved;
    if (!std::isfinite(slot.line.slope) || !std::isfinite(slot.line.intercept)) continue;
    if (!LineFusion::transform(back, slot.line, 1e6, moved)) continue;
    moved.predicted = slot.line.predicted;
    slot.line = moved;
  }
  // The lane centre and field angle the continuity gate compares against move the same way.
  if (last_angle_ && last_centre_) *last_centre_ = offset_after(*last_centre_, *last_angle_, m);
  if (last_angle_) *last_angle_ -= m.dyaw;
  unmatched_distance_ += m.distance;
  unmatched_turn_ += std::abs(m.dyaw);
}

void Selector::count_miss() {
  for (auto& s : sel_.lines) s.found = false;
  sel_.found_count = 0;
  ++sel_.missed_cycles;
  const bool too_far = motion_known_ ? unmatched_distance_ > params_.hold_distance ||
                                           unmatched_turn_ > params_.hold_turn
                                     : sel_.missed_cycles > params_.hold_cycles;
  if (too_far) sel_.status = TrackStatus::Lost;
}

namespace {

// A plant-sized cell, m.
constexpr double kPlantCell = 0.08;

// Plants, not returns: a weed near a lidar gives ten times the returns of a row plant across the
// lane. Each occupied cell of a plant's size counts once, at its centre.
geometry::PointSet occupied_cells(const geometry::PointSet& points) {
  const double cell = kPlantCell;
  std::vector<std::pair<long, long>> cells;
  cells.reserve(points.size());
  for (const auto& p : points)
    if (std::isfinite(p.x) && std::isfinite(p.y))
      cells.emplace_back(std::lround(p.x / cell), std::lround(p.y / cell));
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  geometry::PointSet out;
  out.reserve(cells.size());
  for (const auto& [cx, cy] : cells)
    out.push_back({static_cast<double>(cx) * cell, static_cast<double>(cy) * cell, 1.0});
  return out;
}

}  // namespace

bool Selector::row_inside(const geometry::PointSet& plants, double slope, double a, double b,
                          double x_from, double x_to) const {
  if (plants.empty() || !(params_.init_interior_ratio > 0.0)) return false;
  const double band = params_.init_interior_band;
  const double norm = std::sqrt(slope * slope + 1.0);
  const double lo = std::min(a, b), hi = std::max(a, b);
  std::size_t near_lo = 0, near_hi = 0;
  std::vector<std::pair<double, double>> inside;  // across, along
  for (const auto& q : plants) {
    if (q.x < x_from || q.x > x_to) continue;
    const double across = (q.y - slope * q.x) / norm;
    if (std::abs(across - lo) <= band) ++near_lo;
    if (std::abs(across - hi) <= band) ++near_hi;
    if (across > lo + band && across < hi - band)
      inside.emplace_back(across, (q.x + slope * q.y) / norm);
  }
  const std::size_t weaker = std::min(near_lo, near_hi);
  if (weaker == 0 || inside.empty()) return false;
  std::sort(inside.begin(), inside.end());
  // The plants of a window of cells: neighbouring cells along the line (up to a diagonal step
  // and a half) are one stem seen from a few places.
  const auto plants_in = [&](std::size_t first, std::size_t last) {
    std::vector<double> along;
    for (std::size_t k = first; k <= last; ++k) along.push_back(inside[k].second);
    std::sort(along.begin(), along.end());
    std::size_t n = 1;
    for (std::size_t k = 1; k < along.size(); ++k)
      if (along[k] - along[k - 1] > 1.5 * kPlantCell) ++n;
    return n;
  };
  // The densest band that holds a row's worth of plants; its plants are counted only when it
  // would be the densest so far.
  std::size_t densest = 0;
  for (std::size_t i = 0, j = 0; j < inside.size(); ++j) {
    while (inside[j].first - inside[i].first > band) ++i;
    const std::size_t cells = j - i + 1;
    if (cells > densest && plants_in(i, j) >= params_.init_interior_min_plants) densest = cells;
  }
  if (densest == 0) return false;
  const double width = hi - lo - 2.0 * band;
  const double average = static_cast<double>(inside.size()) * std::min(1.0, band / width);
  return static_cast<double>(densest) >=
             params_.init_interior_ratio * static_cast<double>(weaker) &&
         static_cast<double>(densest) >= params_.init_interior_contrast * average;
}

void Selector::initialise(const geometry::LineList& c, const geometry::PointSet& points) {
  // Best support on each side of the robot (left: offset > 0), among lines running roughly along
  // the robot.
  const auto along = [&](const geometry::Line& l) {
    return std::isfinite(l.slope) && std::isfinite(l.intercept) &&
           std::abs(std::atan(l.slope)) <= params_.init_max_angle;
  };
  std::size_t max_left = 0, max_right = 0, aligned = 0;
  std::vector<std::pair<double, double>> headings;  // (angle, support)
  for (const auto& l : c) {
    if (!along(l)) continue;
    ++aligned;
    auto& m = l.perpendicular_offset() > 0.0 ? max_left : max_right;
    m = std::max(m, l.support);
    headings.emplace_back(std::atan(l.slope),
                          static_cast<double>(std::max<std::size_t>(l.support, 1)));
  }
  sel_.init_heading =
      headings.empty() ? std::numeric_limits<double>::quiet_NaN() : weighted_median(headings);
  const auto weak = [&](const geometry::Line& l) {
    const std::size_t m = l.perpendicular_offset() > 0.0 ? max_left : max_right;
    return static_cast<double>(l.support) < params_.init_min_support * static_cast<double>(m);
  };
  // A pair is judged as two parallel lines, each through its own fitted segment: seen from before
  // the rows, where the segments lie metres ahead, the lines' own slopes would carry their
  // errors into the offsets at the robot and make one row fitted twice look like two.
  std::optional<geometry::Line> best_left, best_right;
  double best = std::numeric_limits<double>::infinity();
  std::size_t straddling = 0, too_close = 0, bad_spacing = 0, not_parallel = 0, row_between = 0;
  std::optional<geometry::PointSet> plants;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      const auto& p = c[i];
      const auto& q = c[j];
      if (!along(p) || !along(q) || weak(p) || weak(q)) continue;
      const double a = 0.5 * (p.slope + q.slope);
      const double op = offset_with_slope(p, a), oq = offset_with_slope(q, a);
      if (op * oq >= 0.0) continue;  // must lie either side of the robot
      ++straddling;
      if (std::abs(std::atan(p.slope) - std::atan(q.slope)) > params_.init_same_angle) {
        ++not_parallel;
        continue;
      }
      if (std::min(std::abs(op), std::abs(oq)) < params_.init_wheel_clearance) {
        ++too_close;
        continue;
      }
      const double spacing = std::abs(op - oq);
      if (spacing < params_.min_row_spacing || spacing > params_.max_row_spacing) {
        ++bad_spacing;
        continue;
      }
      if (!plants) plants = occupied_cells(points);  // once a pair is otherwise a lane
      // A row between two rows runs beside them: plants before one of them starts or past
      // where it ends are not counted (weeds in line behind a robot whose left row starts
      // 1.5 m ahead of it refused its lane, and it stood there).
      constexpr double kBeside = 0.5;  // m, beyond the rows' common extent
      const double x_from = std::max(p.x_min, q.x_min) - kBeside;
      const double x_to = std::min(p.x_max, q.x_max) + kBeside;
      if (row_inside(*plants, a, op, oq, x_from, x_to)) {
        ++row_between;
        continue;
      }
      const double score = std::max(std::abs(op), std::abs(oq));
      if (score < best) {
        best = score;
        const double norm = std::sqrt(a * a + 1.0);
        geometry::Line left = op > 0.0 ? p : q, right = op > 0.0 ? q : p;
        left.slope = right.slope = a;
        left.intercept = std::max(op, oq) * norm;
        right.intercept = std::min(op, oq) * norm;
        best_left = left;
        best_right = right;
      }
    }
  if (!best_left) {
    init_note_ = std::to_string(c.size()) + " lines, " + std::to_string(aligned) +
                 " within the heading limit, " + std::to_string(max_left > 0 ? 1 : 0) + "/" +
                 std::to_string(max_right > 0 ? 1 : 0) + " sides with a row";
    if (straddling > 0)
      init_note_ += "; of " + std::to_string(straddling) + " pairs either side of the robot, " +
                    std::to_string(not_parallel) + " not parallel, " + std::to_string(too_close) +
                    " with a row under a wheel, " + std::to_string(bad_spacing) +
                    " with an implausible spacing, " + std::to_string(row_between) +
                    " with a row between them";
    else
      init_note_ += "; no pair of rows lies either side of the robot";
    return;
  }
  const double a = 0.5 * (best_left->slope + best_right->slope);
  init_slopes_.push_back(a);
  init_spacings_.push_back(best_left->perpendicular_offset() - best_right->perpendicular_offset());
  sel_.init_samples = init_slopes_.size();
  init_note_ = "lane found in " + std::to_string(sel_.init_samples) + " of " +
               std::to_string(params_.init_samples) + " periods";
  if (sel_.init_samples < params_.init_samples) return;
  // Medians: one period that took a weed line for a row does not bend the lane.
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double slope = median(init_slopes_);
  sel_.row_spacing = median(init_spacings_);
  init_note_.clear();
  const std::size_t half = params_.num_lines / 2;
  const double step = sel_.row_spacing * perpendicular(slope);
  for (std::size_t i = 0; i < params_.num_lines; ++i) {
    auto& s = sel_.lines[i];
    s = SelectedLine{};
    s.line.slope = slope;
    if (i < half)
      s.line.intercept = best_left->intercept + static_cast<double>(half - 1 - i) * step;
    else
      s.line.intercept = best_right->intercept - static_cast<double>(i - half) * step;
    s.line.predicted = true;
  }
  // The centre pair of the last sample is what was seen; keep its extents.
  sel_.lines[half - 1] = SelectedLine{*best_left, true};
  sel_.lines[half] = SelectedLine{*best_right, true};
  sel_.lines[half - 1].line.predicted = false;
  sel_.lines[half].line.predicted = false;
  sel_.found_count = 2;
  sel_.missed_cycles = 0;
  sel_.status = TrackStatus::Tracking;
  sel_.init_heading = std::numeric_limits<double>::quiet_NaN();
  last_centre_ = lane_centre(sel_);
  last_angle_ = field_angle(sel_);
  spacing_info_ = params_.spacing_prior_weight;
  spacing_weighted_ = params_.spacing_prior_weight * sel_.row_spacing;
}

void Selector::track(const geometry::LineList& c) {
  const std::size_t n = params_.num_lines;
  // Every (slot, candidate) pair within the largest tolerance, keyed by the first delta step at
  // which Algorithm 5 would accept it, then by closeness. Greedy one-to-one assignment makes the
  // closest match win and no line fill two slots.
  struct Pair {
    std::size_t level, slot, cand;
    double cost;
  };
  std::vector<Pair> pairs;
  const auto levels = static_cast<std::size_t>(std::floor(
                          (params_.delta_max - params_.delta_start) / params_.delta_step + 1e-9)) +
                      1;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& prev = sel_.lines[i].line;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const double da = std::abs(c[k].slope - prev.slope);  // per slot, not the field slope
      const double db = std::abs(c[k].intercept - prev.intercept);
      for (std::size_t lv = 0; lv < levels; ++lv) {
        const double delta = params_.delta_start + static_cast<double>(lv) * params_.delta_step;
        if (da <= delta + 1e-12 && db <= params_.intercept_factor * delta + 1e-12) {
          pairs.push_back({lv, i, k, da + db});
          break;
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    return x.level != y.level ? x.level < y.level : x.cost < y.cost;
  });
  std::vector<bool> slot_done(n, false), cand_done(c.size(), false);
  std::size_t found = 0;
  std::vector<SelectedLine> next = sel_.lines;
  for (auto& s : next) s.found = false;
  for (const auto& p : pairs) {
    if (slot_done[p.slot] || cand_done[p.cand]) continue;
    slot_done[p.slot] = cand_done[p.cand] = true;
    next[p.slot].line = c[p.cand];
    next[p.slot].line.predicted = false;
    next[p.slot].found = true;
    ++found;
  }
  if (found == 0) {
    // Keep the last selection so that tracking can resume; flag it as not seen.
    count_miss();
    return;
  }
  std::vector<SelectedLine> held = std::move(sel_.lines);
  sel_.lines = std::move(next);
  sel_.found_count = found;
  correct_slip();
  reject_inconsistent();
  reject_jumps();
  if (sel_.found_count == 0) {
    // Everything found was implausible: as a cycle without any match.
    sel_.lines = std::move(held);
    count_miss();
    return;
  }
  sel_.missed_cycles = 0;
  unmatched_distance_ = 0.0;
  unmatched_turn_ = 0.0;
  sel_.status = TrackStatus::Tracking;
  refine_spacing();
  double slope_sum = 0.0, weight_sum = 0.0;
  for (const auto& s : sel_.lines) {
    if (!s.found) continue;
    const double w = slope_weight(s.line);
    slope_sum += w * s.line.slope;
    weight_sum += w;
  }
  predict_missing(slope_sum / weight_sum);
  if (const auto c = lane_centre(sel_)) last_centre_ = c;
  if (const auto a = field_angle(sel_)) last_angle_ = a;
}

void Selector::reject_jumps() {
  if (!(params_.jump_gate > 0.0) || !last_centre_ || !last_angle_ || sel_.found_count == 0 ||
      !(sel_.row_spacing > 0.0))
    return;
  std::vector<bool> ok(sel_.lines.size(), false);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < sel_.lines.size(); ++i) {
    const auto& s = sel_.lines[i];
    if (!s.found) continue;
    ok[i] = std::abs(implied_lane_centre(sel_, i) - *last_centre_) <= params_.jump_gate &&
            std::abs(std::atan(s.line.slope) - *last_angle_) <= params_.jump_angle;
    if (ok[i]) ++kept;
  }
  if (kept == 0) {
    if (++jump_cycles_ > params_.jump_relock_cycles) {
      jump_cycles_ = 0;  // the rows really are there: re-lock on them
      return;
    }
  } else {
    jump_cycles_ = 0;
  }
  for (std::size_t i = 0; i < sel_.lines.size(); ++i) {
    if (!sel_.lines[i].found || ok[i]) continue;
    sel_.lines[i].found = false;
    --sel_.found_count;
  }
}

void Selector::correct_slip() {
  if (!(params_.slip_tolerance > 0.0) || !last_centre_ || !(sel_.row_spacing > 0.0)) return;
  std::vector<std::pair<double, double>> centres;
  for (std::size_t i = 0; i < sel_.lines.size(); ++i)
    if (sel_.lines[i].found)
      centres.emplace_back(implied_lane_centre(sel_, i), offset_weight(sel_.lines[i].line));
  if (centres.empty()) return;
  const double jump = (weighted_median(centres) - *last_centre_) / sel_.row_spacing;
  const long k = std::lround(jump);
  if (k == 0 || std::abs(jump - static_cast<double>(k)) > params_.slip_tolerance) return;
  // A row in slot i with a centre k spacings off belongs to slot i - k.
  const auto n = static_cast<long>(sel_.lines.size());
  std::vector<SelectedLine> next(sel_.lines.size());
  std::size_t found = 0;
  for (long i = 0; i < n; ++i) {
    const long j = i - k;
    if (!sel_.lines[static_cast<std::size_t>(i)].found || j < 0 || j >= n) continue;
    next[static_cast<std::size_t>(j)] = sel_.lines[static_cast<std::size_t>(i)];
    ++found;
  }
  if (found == 0) return;
  sel_.lines = std::move(next);
  sel_.found_count = found;
}

void Selector::reject_inconsistent() {
  if (sel_.found_count < 2 || !(sel_.row_spacing > 0.0)) return;
  std::vector<std::pair<double, double>> centres, angles;
  for (std::size_t i = 0; i < sel_.lines.size(); ++i) {
    const auto& s = sel_.lines[i];
    if (!s.found) continue;
    centres.emplace_back(implied_lane_centre(sel_, i), offset_weight(s.line));
    angles.emplace_back(std::atan(s.line.slope), slope_weight(s.line));
  }
  const double c = weighted_median(centres);
  const double a = weighted_median(angles);
  for (std::size_t i = 0; i < sel_.lines.size(); ++i) {
    auto& s = sel_.lines[i];
    if (!s.found) continue;
    const bool off = params_.consistency_tolerance > 0.0 &&
                     std::abs(implied_lane_centre(sel_, i) - c) > params_.consistency_tolerance;
    const bool turned = params_.consistency_angle > 0.0 &&
                        std::abs(std::atan(s.line.slope) - a) > params_.consistency_angle;
    if (!off && !turned) continue;
    s.found = false;
    --sel_.found_count;
  }
}

void Selector::refine_spacing() {
  if (!params_.refine_spacing || sel_.found_count < 2 || !(sel_.row_spacing > 0.0)) return;
  // Weighted least squares of offset_i = c + place_i d over the found slots. Each row's offset
  // is taken through its own segment's centre along the field's direction: extrapolated to the
  // robot along its own slope, a row seen only metres ahead (before the first plants, at a row
  // end) carries a few hundredths of a radian of slope error into centimetres of offset, and the
  // spacing learnt from such rows misplaces every lane centre drawn from it.
  const auto angle = field_angle(sel_);
  if (!angle) return;
  const double field_slope = std::tan(*angle);
  const double half = static_cast<double>(sel_.lines.size()) / 2.0 - 0.5;
  double sw = 0.0, sp = 0.0, so = 0.0, spp = 0.0, spo = 0.0;
  for (std::size_t i = 0; i < sel_.lines.size(); ++i) {
    const auto& s = sel_.lines[i];
    if (!s.found) continue;
    const double w = offset_weight(s.line);
    const double place = half - static_cast<double>(i);
    const double o = offset_with_slope(s.line, field_slope);
    sw += w;
    sp += w * place;
    so += w * o;
    spp += w * place * place;
    spo += w * place * o;
  }
  const double info = spp - sp * sp / sw;  // weighted spread of the places
  if (!(info > 1e-9)) return;
  const double d = (spo - sp * so / sw) / info;
  if (!std::isfinite(d) || std::abs(d - sel_.row_spacing) > params_.spacing_gate * sel_.row_spacing)
    return;
  spacing_info_ += info;
  spacing_weighted_ += info * d;
  sel_.row_spacing = std::clamp(spacing_weighted_ / spacing_info_, params_.min_row_spacing,
                                params_.max_row_spacing);
}

void Selector::predict_missing(double field_slope) {
  // Every missing slot from the lane centre that all rows found this cycle agree on, moved by
  // whole row spacings and re-expressed with the field slope (slots run left to right, i.e.
  // decreasing intercept). Not from last cycle's intercepts, which the robot's motion has
  // made stale.
  const auto centre = lane_centre(sel_);
  if (!centre) return;
  for (std::size_t i = 0; i < sel_.lines.size(); ++i)
    if (!sel_.lines[i].found) sel_.lines[i] = predicted_slot(*centre, field_slope, i);
}

SelectedLine Selector::predicted_slot(double centre, double slope, std::size_t i) const {
  const std::size_t n = sel_.lines.size();
  const double offset =
      centre + (static_cast<double>(n) / 2.0 - 0.5 - static_cast<double>(i)) * sel_.row_spacing;
  geometry::Line l;
  l.slope = slope;
  l.intercept = offset * perpendicular(slope);
  l.predicted = true;
  return SelectedLine{l, false};
}

void Selector::realign(double centre, double angle) {
  if (sel_.status == TrackStatus::Initialising || !(sel_.row_spacing > 0.0) ||
      !std::isfinite(centre) || !(std::abs(angle) < 1.5))
    return;
  const double slope = std::tan(angle);
  for (std::size_t i = 0; i < sel_.lines.size(); ++i)
    sel_.lines[i] = predicted_slot(centre, slope, i);
  sel_.found_count = 0;
  last_centre_ = centre;
  last_angle_ = angle;
  jump_cycles_ = 0;
}

void Selector::shift_lanes(int lanes) {
  if (sel_.status == TrackStatus::Initialising || lanes == 0) return;
  const auto n = static_cast<long>(sel_.lines.size());
  if (lanes >= n || -lanes >= n)
    throw std::invalid_argument("selector: shift_lanes(" + std::to_string(lanes) +
                                ") exceeds num_lines");
  std::vector<SelectedLine> next(sel_.lines.size());
  std::vector<bool> have(sel_.lines.size(), false);
  // Moving toward +y, the row that was slot i becomes slot i + lanes.
  for (long i = 0; i < n; ++i) {
    const long j = i + lanes;
    if (j < 0 || j >= n) continue;
    next[static_cast<std::size_t>(j)] = sel_.lines[static_cast<std::size_t>(i)];
    have[static_cast<std::size_t>(j)] = true;
  }
  // Fill the new outer slots from their nearest kept neighbour.
  for (long i = 0; i < n; ++i) {
    if (have[static_cast<std::size_t>(i)]) continue;
    const long from = lanes > 0 ? std::min<long>(lanes, n - 1) : std::max<long>(n - 1 + lanes, 0);
    const auto& a = next[static_cast<std::size_t>(from)].line;
    geometry::Line l;
    l.slope = a.slope;
    l.intercept = (a.perpendicular_offset() + static_cast<double>(from - i) * sel_.row_spacing) *
                  perpendicular(a.slope);
    l.predicted = true;
    next[static_cast<std::size_t>(i)] = SelectedLine{l, false};
  }
  sel_.lines = std::move(next);
  if (last_centre_) *last_centre_ += static_cast<double>(lanes) * sel_.row_spacing;
  sel_.found_count = static_cast<std::size_t>(
      std::count_if(sel_.lines.begin(), sel_.lines.end(), [](const auto& s) { return s.found; }));
}

}  // namespace engrais::navigation
