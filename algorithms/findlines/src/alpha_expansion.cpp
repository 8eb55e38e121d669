#include "engrais/findlines/alpha_expansion.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "engrais/findlines/min_cut.hpp"

namespace engrais::findlines {
namespace {

struct Normal {
  double nx, ny, c;
  double distance(const geometry::Point2& p) const { return std::abs(nx * p.x + ny * p.y + c); }
};

void normals_of(std::span<const LineCoefficients> lines, std::vector<Normal>& out) {
  out.clear();
  for (const auto& l : lines) {
    const double s = 1.0 / std::sqrt(l.slope * l.slope + 1.0);
    out.push_back({l.slope * s, -s, l.intercept * s});
  }
}

// Data cost of `label` for point p; infinity when inadmissible.
double data_cost(const LabellingProblem& pr, const std::vector<Normal>& normals, std::size_t p,
                 std::int32_t label) {
  if (label == kOutlierLabel) return pr.outlier_penalty;
  if (label < 0 || static_cast<std::size_t>(label) >= normals.size()) {
    return std::numeric_limits<double>::infinity();
  }
  const double d = normals[static_cast<std::size_t>(label)].distance(pr.points[p]);
  return d < pr.outlier_distance ? d : std::numeric_limits<double>::infinity();
}

double energy_with(const LabellingProblem& pr, const std::vector<Normal>& normals,
                   std::span<const std::int32_t> labels) {
  double e = 0.0;
  for (std::size_t p = 0; p < labels.size(); ++p) e += data_cost(pr, normals, p, labels[p]);
  if (pr.neighbourhood != nullptr) {
    for (const auto& edge : pr.neighbourhood->edges) {
      if (labels[edge.p] != labels[edge.q]) e += edge.weight;
    }
  }
  return e;
}

void check_sizes(const LabellingProblem& pr, std::size_t labels) {
  if (labels != pr.points.size()) {
    throw std::invalid_argument("findlines labelling: labels.size() != points.size()");
  }
  if (pr.neighbourhood != nullptr && pr.neighbourhood->size() != pr.points.size()) {
    throw std::invalid_argument("findlines labelling: neighbourhood built for other points");
  }
}

}  // namespace

double labelling_energy(const LabellingProblem& problem, std::span<const std::int32_t> labels) {
  check_sizes(problem, labels.size());
  std::vector<Normal> normals;
  normals_of(problem.lines, normals);
  return energy_with(problem, normals, labels);
}

void greedy_labelling(const LabellingProblem& problem, std::span<std::int32_t> labels) {
  check_sizes(problem, labels.size());
  std::vector<Normal> normals;
  normals_of(problem.lines, normals);
  for (std::size_t p = 0; p < labels.size(); ++p) {
    double best = problem.outlier_distance;
    std::int32_t label = kOutlierLabel;
    for (std::size_t j = 0; j < normals.size(); ++j) {
      const double d = normals[j].distance(problem.points[p]);
      if (d < best) {
        best = d;
        label = static_cast<std::int32_t>(j);
      }
    }
    labels[p] = label;
  }
}

struct AlphaExpansion::Impl {
  std::vector<Normal> normals;
  std::vector<double> current_cost;   // D_p(L(p))
  std::vector<std::int32_t> node_of;  // graph vertex of point p, -1 when not in the band
  std::vector<std::uint32_t> band;    // points in the graph
  std::vector<double> alpha_cost;     // D_p(alpha) for band points
  // Unary cost of keeping / switching, per band point; sized once per run to every point, so
  // that no move pays for resizing (zero-filling) them.
  std::vector<double> cost0, cost1;
  std::vector<std::size_t> settled_at;  // per label + 1: move count when it last changed nothing
  MinCut cut;

  // The points that may take each label (label + 1: L_empty first) and their data costs, found
  // once per run instead of once per expansion.
  void find_admissible(const LabellingProblem& pr);
  // Returns true when some label changed.
  bool expand(const LabellingProblem& pr, std::span<std::int32_t> labels, std::int32_t alpha);
  // The move on the band gathered by expand().
  bool cut_band(const LabellingProblem& pr, std::span<std::int32_t> labels, std::int32_t alpha);

  std::vector<std::uint32_t> admissible_offsets, admissible_point;
  std::vector<double> admissible_cost;
};

void AlphaExpansion::Impl::find_admissible(const LabellingProblem& pr) {
  const std::size_t n = pr.points.size();
  admissible_offsets.assign(1, 0);
  admissible_point.clear();
  admissible_cost.clear();
  // L_empty takes every point (data_cost's first case).
  for (std::size_t p = 0; p < n; ++p) {
    admissible_point.push_back(static_cast<std::uint32_t>(p));
    admissible_cost.push_back(pr.outlier_penalty);
  }
  admissible_offsets.push_back(static_cast<std::uint32_t>(admissible_point.size()));
  // A line takes the points closer than outlier_distance (data_cost's last case, inlined: this
  // loop runs over every label and point once per run).
  for (const Normal& line : normals) {
    for (std::size_t p = 0; p < n; ++p) {
      const double d = line.distance(pr.points[p]);
      if (!(d < pr.outlier_distance)) continue;
      admissible_point.push_back(static_cast<std::uint32_t>(p));
      admissible_cost.push_back(d);
    }
    admissible_offsets.push_back(static_cast<std::uint32_t>(admissible_point.size()));
  }
}

bool AlphaExpansion::Impl::expand(const LabellingProblem& pr, std::span<std::int32_t> labels,
                                  std::int32_t alpha) {
  band.clear();
  alpha_cost.clear();
  const auto slot = static_cast<std::size_t>(alpha + 1);
  for (std::uint32_t k = admissible_offsets[slot]; k < admissible_offsets[slot + 1]; ++k) {
    const std::uint32_t p = admissible_point[k];
    if (labels[p] == alpha) continue;
    node_of[p] = static_cast<std::int32_t>(band.size());
    band.push_back(p);
    alpha_cost.push_back(admissible_cost[k]);
  }
  if (band.empty()) return false;
  const bool changed = cut_band(pr, labels, alpha);
  for (const std::uint32_t p : band) node_of[p] = -1;
  return changed;
}

bool AlphaExpansion::Impl::cut_band(const LabellingProblem& pr, std::span<std::int32_t> labels,
                                    std::int32_t alpha) {
  const std::size_t m = band.size();
  // The pair arcs go straight into the graph; when no point gains (below) it is dropped unused.
  cut.reset(static_cast<std::uint32_t>(m));
  const Neighbourhood* nb = pr.neighbourhood;
  for (std::size_t i = 0; i < m; ++i) {
    const std::uint32_t p = band[i];
    const std::int32_t label_p = labels[p];
    double keep = current_cost[p];
    double take = alpha_cost[i];
    if (nb != nullptr) {
      const auto self = static_cast<std::uint32_t>(i);
      for (std::uint32_t a = nb->offsets[p]; a < nb->offsets[p + 1]; ++a) {
        const std::uint32_t q = nb->adjacent[a];
        const double w = nb->adjacent_weight[a];
        const std::int32_t label_q = labels[q];
        const std::int32_t jq = node_of[q];
        if (jq >= 0) {
          if (q < p) continue;  // each pair once
          // The Potts term on the move variables (x = 1: switch to alpha), with no unary part
          // for neighbours that agree, so that only real gains reach the sink:
          //   same label:      w |x_p - x_q|          -> arcs p -> q and q -> p of w
          //   different labels: w (1 - x_p x_q) = w (1 - x_p) + w x_p (1 - x_q)
          //                                          -> w on keeping p, arc q -> p of w
          const auto j = static_cast<std::uint32_t>(jq);
          if (label_p == label_q) {
            cut.add_edge(self, j, w, w);
          } else {
            keep += w;
            cut.add_edge(j, self, w, 0.0);
          }
        } else {
          // q keeps its label during this move (it is alpha already or may not take alpha).
          if (label_p != label_q) keep += w;
          if (alpha != label_q) take += w;
        }
      }
    }
    cost0[i] = keep;
    cost1[i] = take;
  }
  // Every pairwise term is a non-negative arc, so a move can only pay off when some point gains
  // by switching on its own: with no i -> sink arc nothing reaches the sink and the cut keeps
  // every label. About a third of the expansions end here, before any graph is built.
  bool any_gain = false;
  for (std::size_t i = 0; i < m && !any_gain; ++i) any_gain = cost1[i] < cost0[i];
  if (!any_gain) return false;

  for (std::size_t i = 0; i < m; ++i) {
    // Source side keeps the label; the s->i arc is cut when i switches, the i->t arc when it
    // keeps, so each carries the cost of that choice (minus the common part).
    const double net = cost1[i] - cost0[i];
    const auto node = static_cast<std::uint32_t>(i);
    if (net > 0.0) {
      cut.add_terminal(node, net, 0.0);
    } else if (net < 0.0) {
      cut.add_terminal(node, 0.0, -net);
    }
  }
  cut.solve();

  bool changed = false;
  for (std::size_t i = 0; i < m; ++i) {
    // Sink side: every vertex that can still reach the sink. Free vertices keep their label,
    // so a tie never flips a point back and forth between two labels.
    if (cut.on_sink_side(static_cast<std::uint32_t>(i))) {
      const std::uint32_t p = band[i];
      labels[p] = alpha;
      current_cost[p] = alpha_cost[i];
      changed = true;
    }
  }
  return changed;
}

AlphaExpansion::AlphaExpansion() : impl_(std::make_unique<Impl>()) {}
AlphaExpansion::~AlphaExpansion() = default;
AlphaExpansion::AlphaExpansion(AlphaExpansion&&) noexcept = default;
AlphaExpansion& AlphaExpansion::operator=(AlphaExpansion&&) noexcept = default;

ExpansionStats AlphaExpansion::run(const LabellingProblem& problem, std::span<std::int32_t> labels,
                                   std::size_t max_cycles, std::vector<double>* energy_trace) {
  check_sizes(problem, labels.size());
  Impl& s = *impl_;
  normals_of(problem.lines, s.normals);
  const std::size_t n = labels.size();
  s.current_cost.resize(n);
  s.node_of.assign(n, -1);
  s.cost0.resize(n);
  s.cost1.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    double c = data_cost(problem, s.normals, p, labels[p]);
    if (!std::isfinite(c)) {
      labels[p] = kOutlierLabel;
      c = problem.outlier_penalty;
    }
    s.current_cost[p] = c;
  }
  s.find_admissible(problem);
  if (energy_trace != nullptr) {
    energy_trace->clear();
    energy_trace->push_back(energy_with(problem, s.normals, labels));
  }

  ExpansionStats stats;
  const auto label_count = static_cast<std::int32_t>(s.normals.size());
  // An expansion that changed nothing changes nothing again until some other one moves a point:
  // it is skipped while the move count is the one it last failed at (exact, not a heuristic).
  constexpr std::size_t kNever = std::numeric_limits<std::size_t>::max();
  s.settled_at.assign(static_cast<std::size_t>(label_count) + 1, kNever);
  for (std::size_t cycle = 0; cycle < max_cycles; ++cycle) {
    ++stats.cycles;
    bool any = false;
    for (std::int32_t alpha = kOutlierLabel; alpha < label_count; ++alpha) {
      std::size_t& settled = s.settled_at[static_cast<std::size_t>(alpha + 1)];
      if (settled == stats.moves) continue;
      ++stats.cuts;
      if (s.expand(problem, labels, alpha)) {
        ++stats.moves;
        any = true;
      } else {
        settled = stats.moves;
      }
      if (energy_trace != nullptr) {
        energy_trace->push_back(energy_with(problem, s.normals, labels));
      }
    }
    if (!any) break;
  }
  return stats;
}

}  // namespace engrais::findlines
