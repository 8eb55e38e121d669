#include "engrais/findlines/alpha_expansion.hpp"

// GCC 12 reports a false -Wmaybe-uninitialized inside Boost.Graph's edge iterators (an
// optional<> it cannot see through); it is silenced for these headers only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#pragma GCC diagnostic pop
#include <cmath>
#include <limits>
#include <stdexcept>

namespace engrais::findlines {
namespace {

using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using Graph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS,
    boost::property<
        boost::vertex_color_t, boost::default_color_type,
        boost::property<boost::vertex_distance_t, long,
                        boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor>>>,
    boost::property<
        boost::edge_capacity_t, double,
        boost::property<boost::edge_residual_capacity_t, double,
                        boost::property<boost::edge_reverse_t, Traits::edge_descriptor>>>>;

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
  std::vector<double> cost0, cost1;   // unary cost of keeping / switching, per band point
  Graph graph;

  void add_arc(std::size_t u, std::size_t v, double capacity) {
    const auto e = boost::add_edge(u, v, graph).first;
    const auto r = boost::add_edge(v, u, graph).first;
    boost::put(boost::edge_capacity, graph, e, capacity);
    boost::put(boost::edge_capacity, graph, r, 0.0);
    boost::put(boost::edge_reverse, graph, e, r);
    boost::put(boost::edge_reverse, graph, r, e);
  }

  // Returns true when some label changed.
  bool expand(const LabellingProblem& pr, std::span<std::int32_t> labels, std::int32_t alpha);
};

bool AlphaExpansion::Impl::expand(const LabellingProblem& pr, std::span<std::int32_t> labels,
                                  std::int32_t alpha) {
  const std::size_t n = labels.size();
  band.clear();
  alpha_cost.clear();
  for (std::size_t p = 0; p < n; ++p) {
    node_of[p] = -1;
    if (labels[p] == alpha) continue;
    const double c = data_cost(pr, normals, p, alpha);
    if (!std::isfinite(c)) continue;
    node_of[p] = static_cast<std::int32_t>(band.size());
    band.push_back(static_cast<std::uint32_t>(p));
    alpha_cost.push_back(c);
  }
  if (band.empty()) return false;

  const std::size_t m = band.size();
  const std::size_t source = m, sink = m + 1;
  graph.clear();
  for (std::size_t i = 0; i < m + 2; ++i) boost::add_vertex(graph);
  cost0.assign(m, 0.0);
  cost1.assign(m, 0.0);
  const Neighbourhood* nb = pr.neighbourhood;
  for (std::size_t i = 0; i < m; ++i) {
    const std::uint32_t p = band[i];
    cost0[i] += current_cost[p];
    cost1[i] += alpha_cost[i];
    if (nb == nullptr) continue;
    for (std::uint32_t a = nb->offsets[p]; a < nb->offsets[p + 1]; ++a) {
      const std::uint32_t q = nb->adjacent[a];
      const double w = nb->adjacent_weight[a];
      const std::int32_t jq = node_of[q];
      if (jq >= 0) {
        if (q < p) continue;  // each pair once
        // E(x_p, x_q) with E00 = w[l_p != l_q], E01 = E10 = w, E11 = 0, written as
        // E00 + (E10 - E00) x_p + (E11 - E10) x_q + (E01 + E10 - E00 - E11) (1 - x_p) x_q.
        const double e00 = labels[p] != labels[q] ? w : 0.0;
        cost1[i] += w - e00;
        cost0[static_cast<std::size_t>(jq)] += w;
        add_arc(i, static_cast<std::size_t>(jq), 2.0 * w - e00);
      } else {
        // q keeps its label during this move (it is alpha already or may not take alpha).
        if (labels[p] != labels[q]) cost0[i] += w;
        if (alpha != labels[q]) cost1[i] += w;
      }
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    // Source side keeps the label; the s->i arc is cut when i switches, the i->t arc when it
    // keeps, so each carries the cost of that choice (minus the common part).
    const double net = cost1[i] - cost0[i];
    if (net > 0.0) {
      add_arc(source, i, net);
    } else if (net < 0.0) {
      add_arc(i, sink, -net);
    }
  }
  boost::boykov_kolmogorov_max_flow(graph, source, sink);

  const auto color = boost::get(boost::vertex_color, graph);
  bool changed = false;
  for (std::size_t i = 0; i < m; ++i) {
    // White = sink tree: every vertex that can still reach the sink. Free (grey) vertices keep
    // their label, so a tie never flips a point back and forth between two labels.
    if (boost::get(color, i) == boost::color_traits<boost::default_color_type>::white()) {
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
  for (std::size_t p = 0; p < n; ++p) {
    double c = data_cost(problem, s.normals, p, labels[p]);
    if (!std::isfinite(c)) {
      labels[p] = kOutlierLabel;
      c = problem.outlier_penalty;
    }
    s.current_cost[p] = c;
  }
  if (energy_trace != nullptr) {
    energy_trace->clear();
    energy_trace->push_back(energy_with(problem, s.normals, labels));
  }

  ExpansionStats stats;
  const auto label_count = static_cast<std::int32_t>(s.normals.size());
  for (std::size_t cycle = 0; cycle < max_cycles; ++cycle) {
    ++stats.cycles;
    bool any = false;
    for (std::int32_t alpha = kOutlierLabel; alpha < label_count; ++alpha) {
      ++stats.cuts;
      if (s.expand(problem, labels, alpha)) {
        ++stats.moves;
        any = true;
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
