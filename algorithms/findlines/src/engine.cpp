#include "engine.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include "engrais/findlines/clustering.hpp"

namespace engrais::findlines::detail {
namespace {

// Consecutive points farther apart than this are not taken as neighbours on one row when the
// first call estimates the row direction (stems are 0.15-0.3 m apart, rows 1-1.5 m).
constexpr double kSlopeProbeGap = 0.6;
// Distances below the range noise do not gain more weight in the L1 reweighting.
constexpr double kL1Floor = 0.01;

}  // namespace

void Model::set_line(double slope, double intercept) {
  a = slope;
  b = intercept;
  const double s = 1.0 / std::sqrt(slope * slope + 1.0);
  nx = slope * s;
  ny = -s;
  c = intercept * s;
}

Engine::Engine(const Variant& variant, const Params& params, std::uint64_t seed)
    : variant_(variant),
      params_(params),
      fit_{params.orthogonal_fit, params.weighted_fit},
      labelling_(variant.cluster ? params.clustered_labelling : params.raw_labelling),
      rng_(seed) {
  params_.validate();
}

void Engine::reset() {
  carried_.clear();
  has_carried_slope_ = false;
}

void Engine::prepare(std::span<const geometry::Point2> raw) {
  push_to_stem_centres(raw, params_.stem_radius, corrected_);
  points_.clear();
  if (variant_.cluster) {
    cluster_center_of_mass(corrected_, params_.cluster_epsilon, points_);
  } else {
    points_ = corrected_;
  }
  const std::size_t n = points_.size();
  px_.resize(n);
  py_.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    px_[p] = points_[p].x;
    py_[p] = points_[p].y;
  }
  build_knn_neighbourhood(points_, params_.neighbourhood_k, params_.zeta, params_.lambda,
                          neighbourhood_, params_.neighbourhood_scan_order);
  label_.assign(n, kOutlierLabel);
  mask_.assign(n, 0);
  point_side_.assign(n, 0);
  if (variant_.split_sides) {
    const double s = side_slope();
    for (std::size_t p = 0; p < n; ++p) {
      point_side_[p] = points_[p].y - s * points_[p].x >= 0.0 ? 1 : -1;
    }
  }
  models_.clear();
  if (variant_.persistent) {
    for (Model m : carried_) {
      m.support = 0;
      m.energy = 0.0;
      models_.push_back(m);
    }
  }
}

double Engine::side_slope() const {
  if (has_carried_slope_) return carried_slope_;
  // First call: the median direction of short hops between consecutive points, which mostly
  // join neighbouring stems of one row.
  std::vector<double> angles;
  angles.reserve(points_.size());
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double dx = points_[i].x - points_[i - 1].x, dy = points_[i].y - points_[i - 1].y;
    const double d2 = dx * dx + dy * dy;
    if (d2 <= 0.0 || d2 > kSlopeProbeGap * kSlopeProbeGap) continue;
    double t = std::atan2(dy, dx);
    if (t > std::numbers::pi / 2) t -= std::numbers::pi;
    if (t <= -std::numbers::pi / 2) t += std::numbers::pi;
    angles.push_back(t);
  }
  if (angles.empty()) return 0.0;
  auto mid = angles.begin() + static_cast<std::ptrdiff_t>(angles.size() / 2);
  std::nth_element(angles.begin(), mid, angles.end());
  return std::tan(*mid);
}

void Engine::build_pools() {
  pool_.clear();
  for (std::uint32_t p = 0; p < points_.size(); ++p) {
    if (variant_.shared_points || label_[p] == kOutlierLabel) pool_.push_back(p);
  }
  if (!variant_.split_sides) return;
  // docs/design/findlines.md, section 6.2: a line that takes points from both sides of the robot
  // crosses the lane, so a line seeded on one side may only take points of that side. The sides are
  // split by a line through the sensor along the rows (the previous call's lines, or the estimate
  // in side_slope()), not by the sign of y: with the robot at an angle, the far points of the row
  // on the left have y < 0.
  pos_pool_.clear();
  neg_pool_.clear();
  for (const std::uint32_t p : pool_) (point_side_[p] > 0 ? pos_pool_ : neg_pool_).push_back(p);
}

void Engine::sample_from(const std::vector<std::uint32_t>& pool, std::size_t count, int side) {
  const std::size_t k = params_.samples_per_model;
  if (pool.size() < k) return;
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  std::uint32_t chosen[8];
  const std::size_t draw = std::min<std::size_t>(k, 8);
  for (std::size_t c = 0; c < count; ++c) {
    for (std::size_t i = 0; i < draw; ++i) {
      bool fresh = false;
      while (!fresh) {
        chosen[i] = pool[pick(rng_)];
        fresh = std::find(chosen, chosen + i, chosen[i]) == chosen + i;
      }
    }
    LineAccumulator acc;
    for (std::size_t i = 0; i < draw; ++i) acc.add(points_[chosen[i]]);
    if (const auto line = acc.solve(fit_.orthogonal)) {
      Model m;
      m.set_line(line->slope, line->intercept);
      m.side = side;
      models_.push_back(m);
    }
  }
}

void Engine::populate() {
  build_pools();
  std::size_t count = 0;
  if (variant_.genetic_fill) {
    // Always up to the full population, however many were kept.
    count = params_.population_size > models_.size() ? params_.population_size - models_.size() : 0;
  } else {
    count = pool_.size() / params_.divide_factor;
  }
  if (variant_.shared_points) {
    // The membership masks hold at most 64 lines.
    count = std::min<std::size_t>(count, 64 - std::min<std::size_t>(models_.size(), 64));
  }
  if (count == 0) return;
  if (variant_.split_sides) {
    sample_from(pos_pool_, count / 2, 1);
    sample_from(neg_pool_, count - count / 2, -1);
  } else {
    sample_from(pool_, count, 0);
  }
}

void Engine::compact(const std::vector<char>& keep) {
  const std::size_t m = models_.size();
  remap_.assign(m, kOutlierLabel);
  std::size_t next = 0;
  for (std::size_t j = 0; j < m; ++j) {
    if (keep[j]) {
      remap_[j] = static_cast<std::int32_t>(next);
      models_[next++] = models_[j];
    }
  }
  if (next == m) return;
  models_.resize(next);
  if (variant_.shared_points) {
    for (auto& mask : mask_) {
      std::uint64_t out = 0;
      for (std::uint64_t bits = mask; bits != 0; bits &= bits - 1) {
        const std::int32_t r = remap_[static_cast<std::size_t>(std::countr_zero(bits))];
        if (r >= 0) out |= std::uint64_t{1} << r;
      }
      mask = out;
    }
  } else {
    for (auto& l : label_) {
      if (l >= 0) l = remap_[static_cast<std::size_t>(l)];
    }
  }
}

void Engine::fuse() {
  const std::size_t m = models_.size();
  if (m < 2) return;
  // Pairs are compared on their differences only: the original's ratio tests divide by zero and
  // are loose for distant rows. Every pair is visited once.
  flags_.assign(m, 1);
  std::vector<std::int32_t>& into = into_;
  into.assign(m, -1);
  // The lines do not move inside the pair loop: compare them as columns, not 100-byte models.
  slope_.resize(m);
  intercept_.resize(m);
  side_.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    slope_[j] = models_[j].a;
    intercept_[j] = models_[j].b;
    side_[j] = models_[j].side;
  }
  const double max_slope = params_.same_slope_threshold;
  const double max_intercept = params_.same_intercept_threshold;
  bool any = false;
  for (std::size_t i = 0; i < m; ++i) {
    if (!flags_[i]) continue;
    const double ai = slope_[i], bi = intercept_[i];
    const int si = side_[i];
    for (std::size_t j = i + 1; j < m; ++j) {
      if (!flags_[j] || side_[j] != si || std::abs(ai - slope_[j]) > max_slope ||
          std::abs(bi - intercept_[j]) > max_intercept) {
        continue;
      }
      const Model& mi = models_[i];
      const Model& mj = models_[j];
      any = true;
      // The smaller joins the larger; on a tie the earlier one absorbs.
      const std::size_t winner = mj.support > mi.support ? j : i;
      const std::size_t loser = winner == i ? j : i;
      flags_[loser] = 0;
      into[loser] = static_cast<std::int32_t>(winner);
      models_[winner].support += models_[loser].support;
      if (loser == i) break;
    }
  }
  if (!any) return;
  // Follow chains (a loser may have absorbed others before it lost).
  std::vector<char>& absorbed = absorbed_;
  absorbed.assign(m, 0);
  for (std::size_t j = 0; j < m; ++j) {
    auto r = static_cast<std::int32_t>(j);
    while (into[static_cast<std::size_t>(r)] >= 0) r = into[static_cast<std::size_t>(r)];
    into[j] = r == static_cast<std::int32_t>(j) ? -1 : r;
    if (r != static_cast<std::int32_t>(j)) absorbed[static_cast<std::size_t>(r)] = 1;
  }
  if (variant_.shared_points) {
    for (auto& mask : mask_) {
      std::uint64_t out = 0;
      for (std::uint64_t bits = mask; bits != 0; bits &= bits - 1) {
        const auto j = static_cast<std::size_t>(std::countr_zero(bits));
        const std::int32_t r = into[j] >= 0 ? into[j] : static_cast<std::int32_t>(j);
        out |= std::uint64_t{1} << r;
      }
      mask = out;
    }
  } else {
    for (auto& l : label_) {
      if (l >= 0 && into[static_cast<std::size_t>(l)] >= 0) l = into[static_cast<std::size_t>(l)];
    }
  }
  refit(&absorbed);
  compact(flags_);
}

void Engine::assign() {
  const std::size_t n = points_.size();
  const std::size_t m = models_.size();
  const double limit = params_.outlier_distance;
  // Line by line over all points (not point by point over all lines): the inner loop runs over
  // the point columns with the line in registers (rgoppni's, branch-free, vectorises); each point
  // still sees the lines in index order and keeps the first strictly nearest, so the labels are
  // those of the point-major loop.
  const double* px = px_.data();
  const double* py = py_.data();
  const int* side = point_side_.data();
  if (variant_.shared_points) {
    std::uint64_t* mask = mask_.data();
    for (std::size_t p = 0; p < n; ++p) mask[p] = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const Model& model = models_[j];
      const double nx = model.nx, ny = model.ny, c = model.c;
      const int model_side = model.side;
      const std::uint64_t bit = std::uint64_t{1} << j;
      for (std::size_t p = 0; p < n; ++p) {
        // Bitwise, not short-circuit: no branch in the loop.
        const bool take = ((model_side == 0) | (model_side == side[p])) &
                          (std::abs(nx * px[p] + ny * py[p] + c) < limit);
        mask[p] |= bit & (std::uint64_t{0} - static_cast<std::uint64_t>(take));
      }
    }
  } else if (!(warm_ && labelling_ == Labelling::kAlphaExpansion)) {
    // The greedy labelling: the whole of it, or the expansion's starting point on a cold start.
    nearest_.assign(n, limit);
    double* nearest = nearest_.data();
    std::int32_t* label = label_.data();
    for (std::size_t p = 0; p < n; ++p) label[p] = kOutlierLabel;
    for (std::size_t j = 0; j < m; ++j) {
      const Model& model = models_[j];
      const double nx = model.nx, ny = model.ny, c = model.c;
      const int model_side = model.side;
      const auto index = static_cast<std::int32_t>(j);
      for (std::size_t p = 0; p < n; ++p) {
        const double d = std::abs(nx * px[p] + ny * py[p] + c);
        if (d < nearest[p] && (model_side == 0 || model_side == side[p])) {
          nearest[p] = d;
          label[p] = index;
        }
      }
    }
  }
  if (!variant_.shared_points) {
    if (labelling_ == Labelling::kAlphaExpansion && m > 0) {
      lines_.clear();
      for (const auto& model : models_) lines_.push_back({model.a, model.b});
      const LabellingProblem problem{points_, lines_, &neighbourhood_, params_.outlier_penalty,
                                     params_.outlier_distance};
      alpha_.run(problem, label_, params_.alpha_max_cycles);
    }
  }
  update_stats();
}

void Engine::update_stats() {
  for (auto& m : models_) {
    m.support = 0;
    m.energy = 0.0;
    m.x_min = std::numeric_limits<double>::infinity();
    m.x_max = -std::numeric_limits<double>::infinity();
  }
  const auto add = [this](std::size_t j, const geometry::Point2& p) {
    Model& m = models_[j];
    ++m.support;
    m.energy += m.distance(p);
    m.x_min = std::min(m.x_min, p.x);
    m.x_max = std::max(m.x_max, p.x);
  };
  for (std::size_t p = 0; p < points_.size(); ++p) {
    if (variant_.shared_points) {
      for (std::uint64_t bits = mask_[p]; bits != 0; bits &= bits - 1) {
        add(static_cast<std::size_t>(std::countr_zero(bits)), points_[p]);
      }
    } else if (label_[p] >= 0) {
      add(static_cast<std::size_t>(label_[p]), points_[p]);
    }
  }
}

void Engine::refit(const std::vector<char>* only) {
  const std::size_t m = models_.size();
  // Pass 0 is least squares; each further pass reweights by 1 / distance (IRLS), which moves the
  // fit towards the sum of distances of equation (3) (docs/design/findlines.md) and away from weeds
  // inside the outlier band.
  for (std::size_t pass = 0; pass <= params_.l1_refit_passes; ++pass) {
    acc_.assign(m, LineAccumulator{});
    const auto add = [&](std::size_t j, const geometry::Point2& pt, double w) {
      if (only != nullptr && !(*only)[j]) return;
      if (pass > 0) w /= std::max(models_[j].distance(pt), kL1Floor);
      acc_[j].add(pt, w);
    };
    for (std::size_t p = 0; p < points_.size(); ++p) {
      const geometry::Point2& pt = points_[p];
      const double w = fit_.weighted ? pt.weight : 1.0;
      if (variant_.shared_points) {
        for (std::uint64_t bits = mask_[p]; bits != 0; bits &= bits - 1) {
          add(static_cast<std::size_t>(std::countr_zero(bits)), pt, w);
        }
      } else if (label_[p] >= 0) {
        add(static_cast<std::size_t>(label_[p]), pt, w);
      }
    }
    for (std::size_t j = 0; j < m; ++j) {
      if (only != nullptr && !(*only)[j]) continue;
      // A degenerate member set keeps the previous line instead of producing NaN.
      if (const auto line = acc_[j].solve(fit_.orthogonal)) {
        models_[j].set_line(line->slope, line->intercept);
      }
    }
  }
  update_stats();
}

void Engine::count_parallels() {
  for (auto& m : models_) m.parallel = 1;
  for (std::size_t i = 0; i < models_.size(); ++i) {
    for (std::size_t j = i + 1; j < models_.size(); ++j) {
      if (std::abs(models_[i].a - models_[j].a) <= params_.same_slope_threshold) {
        ++models_[i].parallel;
        ++models_[j].parallel;
      }
    }
  }
}

void Engine::select() {
  const std::size_t m = models_.size();
  if (m == 0) return;
  flags_.assign(m, 1);
  switch (variant_.selection) {
    case Selection::kEnergyRatioParallel:
      count_parallels();
      [[fallthrough]];
    case Selection::kEnergyRatio:
      for (std::size_t j = 0; j < m; ++j) {
        const Model& model = models_[j];
        const double n = static_cast<double>(model.support) *
                         (variant_.selection == Selection::kEnergyRatio ? 1.0 : model.parallel);
        if (model.energy >= params_.worst_energy_size_ratio * n) flags_[j] = 0;
      }
      break;
    case Selection::kFitness: {
      const auto keep = std::max(
          static_cast<std::size_t>(std::floor(params_.keep_fraction * static_cast<double>(m))),
          params_.keep_best);
      if (keep >= m) return;
      count_parallels();
      for (auto& model : models_) {
        const double n = static_cast<double>(model.support);
        // Equation (4) of docs/design/findlines.md; lower is better, the b^2 term favours the rows
        // next to the robot.
        model.fitness = (model.b * model.b + params_.fitness_energy_weight * model.energy) /
                        (model.parallel * n * n);
      }
      order_.resize(m);
      for (std::uint32_t j = 0; j < m; ++j) order_[j] = j;
      std::nth_element(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(keep),
                       order_.end(), [this](std::uint32_t x, std::uint32_t y) {
                         return models_[x].fitness < models_[y].fitness ||
                                (models_[x].fitness == models_[y].fitness && x < y);
                       });
      flags_.assign(m, 0);
      for (std::size_t r = 0; r < keep; ++r) flags_[order_[r]] = 1;
      break;
    }
  }
  compact(flags_);
  update_stats();
}

double Engine::energy() const {
  double e = 0.0;
  for (std::size_t p = 0; p < points_.size(); ++p) {
    if (variant_.shared_points) {
      if (mask_[p] == 0) e += params_.outlier_penalty;
      for (std::uint64_t bits = mask_[p]; bits != 0; bits &= bits - 1) {
        e += models_[static_cast<std::size_t>(std::countr_zero(bits))].distance(points_[p]);
      }
    } else {
      e += label_[p] < 0 ? params_.outlier_penalty
                         : models_[static_cast<std::size_t>(label_[p])].distance(points_[p]);
    }
  }
  for (const auto& edge : neighbourhood_.edges) {
    bool differ = false;
    if (variant_.shared_points) {
      // Two points share a label when they share a line or are both outliers; a point never
      // pairs with itself.
      const std::uint64_t a = mask_[edge.p], b = mask_[edge.q];
      differ = (a & b) == 0 && (a | b) != 0;
    } else {
      differ = label_[edge.p] != label_[edge.q];
    }
    if (differ) e += edge.weight;
  }
  return e;
}

Result Engine::make_result(double energy) const {
  Result r;
  r.input_points = points_.size();
  r.energy = energy;
  for (const auto& m : best_models_) {
    if (m.support == 0) continue;
    geometry::Line line;
    line.slope = m.a;
    line.intercept = m.b;
    line.x_min = m.x_min;
    line.x_max = m.x_max;
    line.support = m.support;
    line.energy = m.energy;
    r.lines.push_back(line);
  }
  std::stable_sort(r.lines.begin(), r.lines.end(),
                   [](const geometry::Line& x, const geometry::Line& y) {
                     return std::abs(x.perpendicular_offset()) < std::abs(y.perpendicular_offset());
                   });
  return r;
}

Result Engine::run(std::span<const geometry::Point2> raw) {
  prepare(raw);
  const std::size_t n = points_.size();
  if (n < params_.min_model_points) {
    Result r;
    r.input_points = n;
    r.energy = static_cast<double>(n) * params_.outlier_penalty;
    return r;
  }

  // Acceptance (docs/design/findlines.md, section 3, step 7): a configuration is kept only when it
  // lowers the best energy of this call, which starts at +infinity and is lowered on every
  // improvement (accepting worse configurations, or never lowering the bar, leaves the result to
  // chance).
  double best_energy = std::numeric_limits<double>::infinity();
  best_models_.clear();
  std::size_t stalled = 0;  // consecutive iterations that did not lower the energy
  for (std::size_t it = 0; it < params_.max_iterations; ++it) {
    warm_ = it > 0 && params_.warm_start;
    populate();
    fuse();
    assign();
    flags_.assign(models_.size(), 1);
    for (std::size_t j = 0; j < models_.size(); ++j) {
      if (models_[j].support < params_.min_model_points) flags_[j] = 0;
    }
    compact(flags_);
    refit(nullptr);
    select();
    const double e = energy();
    if (e < best_energy) {
      stalled = 0;
      best_energy = e;
      best_models_ = models_;
      best_label_ = label_;
      best_mask_ = mask_;
    } else {
      if (variant_.stop_when_no_decrease && params_.stall_iterations > 0 &&
          ++stalled >= params_.stall_iterations) {
        break;
      }
      models_ = best_models_;
      label_ = best_label_;
      mask_ = best_mask_;
    }
  }

  Result result = make_result(best_energy);
  if (variant_.persistent) {
    carried_ = best_models_;
    if (!carried_.empty()) {
      // The support-weighted median slope orients the next call's positive / negative split.
      std::vector<std::pair<double, std::size_t>> slopes;
      std::size_t total = 0;
      for (const auto& m : carried_) {
        slopes.emplace_back(m.a, m.support);
        total += m.support;
      }
      std::sort(slopes.begin(), slopes.end());
      std::size_t acc = 0;
      for (const auto& [a, w] : slopes) {
        acc += w;
        if (2 * acc >= total) {
          carried_slope_ = a;
          break;
        }
      }
      has_carried_slope_ = true;
    }
  }
  return result;
}

}  // namespace engrais::findlines::detail
