#include "engrais/findlines/min_cut.hpp"

#include <algorithm>
#include <limits>

namespace engrais::findlines {

void MinCut::reset(std::uint32_t nodes) {
  nodes_ = nodes;
  through_flow_ = 0.0;
  head_.assign(nodes + 2, -1);
  arcs_.clear();
}

void MinCut::add_arc_pair(std::uint32_t from, std::uint32_t to, double capacity, double reverse) {
  const auto e = static_cast<std::int32_t>(arcs_.size());
  arcs_.push_back({capacity, to, head_[from]});
  head_[from] = e;
  arcs_.push_back({reverse, from, head_[to]});
  head_[to] = e + 1;
}

void MinCut::add_terminal(std::uint32_t node, double source_capacity, double sink_capacity) {
  // Flow through source -> node -> sink saturates the smaller arc whatever else happens; only
  // the difference has to go through the graph.
  const double through = std::min(source_capacity, sink_capacity);
  if (through > 0.0) {
    source_capacity -= through;
    sink_capacity -= through;
    through_flow_ += through;
  }
  if (source_capacity > 0.0) add_arc_pair(nodes_, node, source_capacity, 0.0);
  if (sink_capacity > 0.0) add_arc_pair(node, nodes_ + 1, sink_capacity, 0.0);
}

void MinCut::add_edge(std::uint32_t from, std::uint32_t to, double capacity,
                      double reverse_capacity) {
  if (capacity > 0.0 || reverse_capacity > 0.0) {
    add_arc_pair(from, to, std::max(capacity, 0.0), std::max(reverse_capacity, 0.0));
  }
}

bool MinCut::build_levels() {
  const std::uint32_t source = nodes_, sink = nodes_ + 1;
  level_.assign(nodes_ + 2, -1);
  queue_.clear();
  queue_.push_back(source);
  level_[source] = 0;
  for (std::size_t i = 0; i < queue_.size(); ++i) {
    const std::uint32_t u = queue_[i];
    for (std::int32_t e = head_[u]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
      const Arc& arc = arcs_[static_cast<std::size_t>(e)];
      const std::uint32_t v = arc.to;
      if (level_[v] < 0 && arc.residual > 0.0) {
        level_[v] = level_[u] + 1;
        queue_.push_back(v);
      }
    }
  }
  return level_[sink] >= 0;
}

double MinCut::push(std::uint32_t node, double limit) {
  if (node == nodes_ + 1) return limit;
  for (std::int32_t& e = current_[node]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
    const auto index = static_cast<std::size_t>(e);
    const std::uint32_t v = arcs_[index].to;
    if (arcs_[index].residual <= 0.0 || level_[v] != level_[node] + 1) continue;
    const double pushed = push(v, std::min(limit, arcs_[index].residual));
    if (pushed > 0.0) {
      arcs_[index].residual -= pushed;
      arcs_[index ^ 1U].residual += pushed;
      return pushed;
    }
  }
  return 0.0;
}

void MinCut::mark_sink_side() {
  const std::uint32_t sink = nodes_ + 1;
  sink_side_.assign(nodes_ + 2, 0);
  queue_.clear();
  queue_.push_back(sink);
  sink_side_[sink] = 1;
  for (std::size_t i = 0; i < queue_.size(); ++i) {
    const std::uint32_t v = queue_[i];
    for (std::int32_t e = head_[v]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
      const std::uint32_t u = arcs_[static_cast<std::size_t>(e)].to;
      // Arc e is v -> u; its reverse u -> v has residual capacity when u can push into v.
      if (!sink_side_[u] && arcs_[static_cast<std::size_t>(e) ^ 1U].residual > 0.0) {
        sink_side_[u] = 1;
        queue_.push_back(u);
      }
    }
  }
}

double MinCut::solve() {
  double flow = through_flow_;
  constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  while (build_levels()) {
    current_.assign(head_.begin(), head_.end());
    for (double pushed = push(nodes_, kUnbounded); pushed > 0.0;
         pushed = push(nodes_, kUnbounded)) {
      flow += pushed;
    }
  }
  mark_sink_side();
  return flow;
}

}  // namespace engrais::findlines
