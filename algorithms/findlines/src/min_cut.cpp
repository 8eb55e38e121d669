#include "engrais/findlines/min_cut.hpp"

#include <algorithm>

namespace engrais::findlines {

void MinCut::reset(std::uint32_t nodes) {
  nodes_ = nodes;
  through_flow_ = 0.0;
  head_.assign(nodes, -1);
  terminal_.assign(nodes, 0.0);
  arcs_.clear();
}

void MinCut::add_terminal(std::uint32_t node, double source_capacity, double sink_capacity) {
  source_capacity = std::max(source_capacity, 0.0);
  sink_capacity = std::max(sink_capacity, 0.0);
  // Flow through source -> node -> sink saturates the smaller arc whatever else happens; only
  // the difference has to go through the graph.
  through_flow_ += std::min(source_capacity, sink_capacity);
  terminal_[node] += source_capacity - sink_capacity;
}

void MinCut::add_edge(std::uint32_t from, std::uint32_t to, double capacity,
                      double reverse_capacity) {
  capacity = std::max(capacity, 0.0);
  reverse_capacity = std::max(reverse_capacity, 0.0);
  if (!(capacity > 0.0 || reverse_capacity > 0.0)) return;
  const auto e = static_cast<std::int32_t>(arcs_.size());
  arcs_.push_back({capacity, to, head_[from]});
  head_[from] = e;
  arcs_.push_back({reverse_capacity, from, head_[to]});
  head_[to] = e + 1;
}

double MinCut::push_direct() {
  // Most paths of an expansion move are source -> loser -> gainer -> sink; saturating those
  // first leaves little for the level graphs.
  double flow = 0.0;
  for (std::uint32_t u = 0; u < nodes_; ++u) {
    for (std::int32_t e = head_[u]; e >= 0 && terminal_[u] > 0.0;
         e = arcs_[static_cast<std::size_t>(e)].next) {
      Arc& arc = arcs_[static_cast<std::size_t>(e)];
      if (!(arc.residual > 0.0) || !(terminal_[arc.to] < 0.0)) continue;
      const double f = std::min({terminal_[u], arc.residual, -terminal_[arc.to]});
      terminal_[u] -= f;
      terminal_[arc.to] += f;
      arc.residual -= f;
      arcs_[static_cast<std::size_t>(e) ^ 1U].residual += f;
      flow += f;
    }
  }
  return flow;
}

bool MinCut::build_levels() {
  level_.assign(nodes_, -1);
  queue_.clear();
  for (std::uint32_t u = 0; u < nodes_; ++u) {
    if (terminal_[u] > 0.0 && reaches_sink_[u]) {
      level_[u] = 0;
      queue_.push_back(u);
    }
  }
  sink_level_ = -1;
  for (std::size_t i = 0; i < queue_.size(); ++i) {
    const std::uint32_t u = queue_[i];
    if (sink_level_ >= 0 && level_[u] >= sink_level_) break;  // beyond the shortest paths
    if (terminal_[u] < 0.0) {
      sink_level_ = level_[u];
      continue;
    }
    for (std::int32_t e = head_[u]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
      const Arc& arc = arcs_[static_cast<std::size_t>(e)];
      if (level_[arc.to] < 0 && arc.residual > 0.0 && reaches_sink_[arc.to]) {
        level_[arc.to] = level_[u] + 1;
        queue_.push_back(arc.to);
      }
    }
  }
  return sink_level_ >= 0;
}

double MinCut::push(std::uint32_t node, double limit) {
  if (level_[node] == sink_level_) {
    const double f = std::min(limit, -terminal_[node]);
    if (f > 0.0) terminal_[node] += f;
    return std::max(f, 0.0);
  }
  double pushed = 0.0;
  for (std::int32_t& e = current_[node]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
    const auto index = static_cast<std::size_t>(e);
    const std::uint32_t v = arcs_[index].to;
    if (!(arcs_[index].residual > 0.0) || level_[v] != level_[node] + 1) continue;
    const double f = push(v, std::min(limit - pushed, arcs_[index].residual));
    if (f > 0.0) {
      arcs_[index].residual -= f;
      arcs_[index ^ 1U].residual += f;
      pushed += f;
      if (!(pushed < limit)) break;  // keep this arc current: it may have capacity left
    }
  }
  return pushed;
}

void MinCut::mark_sink_side(std::vector<char>& out) {
  out.assign(nodes_, 0);
  queue_.clear();
  for (std::uint32_t u = 0; u < nodes_; ++u) {
    if (terminal_[u] < 0.0) {
      out[u] = 1;
      queue_.push_back(u);
    }
  }
  for (std::size_t i = 0; i < queue_.size(); ++i) {
    const std::uint32_t v = queue_[i];
    for (std::int32_t e = head_[v]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
      const std::uint32_t u = arcs_[static_cast<std::size_t>(e)].to;
      // Arc e is v -> u; its reverse u -> v has residual capacity when u can push into v.
      if (!out[u] && arcs_[static_cast<std::size_t>(e) ^ 1U].residual > 0.0) {
        out[u] = 1;
        queue_.push_back(u);
      }
    }
  }
}

double MinCut::solve() {
  // Only the vertices that can reach the sink at all can carry flow or end on its side: the
  // level graphs are built on them alone, and without a source arc among them there is no flow.
  mark_sink_side(reaches_sink_);
  bool any_source = false;
  for (std::uint32_t u = 0; u < nodes_ && !any_source; ++u) {
    any_source = reaches_sink_[u] && terminal_[u] > 0.0;
  }
  if (!any_source) {
    sink_side_ = reaches_sink_;
    return through_flow_;
  }
  double flow = through_flow_ + push_direct();
  while (build_levels()) {
    current_.assign(head_.begin(), head_.end());
    for (std::uint32_t u = 0; u < nodes_; ++u) {
      if (level_[u] != 0 || !(terminal_[u] > 0.0)) continue;
      const double f = push(u, terminal_[u]);
      terminal_[u] -= f;
      flow += f;
    }
  }
  mark_sink_side(sink_side_);
  return flow;
}

}  // namespace engrais::findlines
