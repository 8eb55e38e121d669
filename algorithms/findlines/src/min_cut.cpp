#include "engrais/findlines/min_cut.hpp"

#include <algorithm>
#include <limits>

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

void MinCut::set_active(std::uint32_t node) {
  if (active_[node]) return;
  active_[node] = 1;
  active_queue_.push_back(node);
}

std::int32_t MinCut::next_active() {
  while (active_head_ < active_queue_.size()) {
    const std::uint32_t node = active_queue_[active_head_++];
    active_[node] = 0;
    if (parent_[node] != kFree) return static_cast<std::int32_t>(node);
  }
  active_queue_.clear();
  active_head_ = 0;
  return -1;
}

std::int32_t MinCut::grow(std::uint32_t i) {
  const bool sink_tree = in_sink_tree_[i] != 0;
  for (std::int32_t e = head_[i]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
    const auto a = static_cast<std::size_t>(e);
    // The source tree grows along i -> j, the sink tree along j -> i (flow runs towards it).
    if (!(arcs_[sink_tree ? a ^ 1U : a].residual > 0.0)) continue;
    const std::uint32_t j = arcs_[a].to;
    if (parent_[j] == kFree) {
      in_sink_tree_[j] = sink_tree ? 1 : 0;
      parent_[j] = static_cast<std::int32_t>(a ^ 1U);
      stamp_[j] = stamp_[i];
      depth_[j] = depth_[i] + 1;
      set_active(j);
    } else if ((in_sink_tree_[j] != 0) != sink_tree) {
      return static_cast<std::int32_t>(sink_tree ? a ^ 1U : a);
    } else if (stamp_[j] <= stamp_[i] && depth_[j] > depth_[i]) {
      // A shorter way to the terminal (the heuristic of the paper keeps the trees shallow).
      parent_[j] = static_cast<std::int32_t>(a ^ 1U);
      stamp_[j] = stamp_[i];
      depth_[j] = depth_[i] + 1;
    }
  }
  return -1;
}

double MinCut::augment(std::int32_t middle) {
  const auto m = static_cast<std::size_t>(middle);
  // Bottleneck: the middle arc, the source tree's arcs parent -> child, the sink tree's arcs
  // child -> parent, and the two terminal residuals.
  double bottleneck = arcs_[m].residual;
  std::uint32_t i = arcs_[m ^ 1U].to;
  for (std::int32_t a = parent_[i]; a != kTerminal; a = parent_[i]) {
    bottleneck = std::min(bottleneck, arcs_[static_cast<std::size_t>(a) ^ 1U].residual);
    i = arcs_[static_cast<std::size_t>(a)].to;
  }
  bottleneck = std::min(bottleneck, terminal_[i]);
  i = arcs_[m].to;
  for (std::int32_t a = parent_[i]; a != kTerminal; a = parent_[i]) {
    bottleneck = std::min(bottleneck, arcs_[static_cast<std::size_t>(a)].residual);
    i = arcs_[static_cast<std::size_t>(a)].to;
  }
  bottleneck = std::min(bottleneck, -terminal_[i]);

  arcs_[m].residual -= bottleneck;
  arcs_[m ^ 1U].residual += bottleneck;
  i = arcs_[m ^ 1U].to;
  for (std::int32_t a = parent_[i]; a != kTerminal; a = parent_[i]) {
    const auto arc = static_cast<std::size_t>(a);
    arcs_[arc].residual += bottleneck;
    arcs_[arc ^ 1U].residual -= bottleneck;
    const std::uint32_t up = arcs_[arc].to;
    if (!(arcs_[arc ^ 1U].residual > 0.0)) {
      parent_[i] = kOrphan;
      orphans_.push_back(i);
    }
    i = up;
  }
  terminal_[i] -= bottleneck;
  if (!(terminal_[i] > 0.0)) {
    terminal_[i] = 0.0;
    parent_[i] = kOrphan;
    orphans_.push_back(i);
  }
  i = arcs_[m].to;
  for (std::int32_t a = parent_[i]; a != kTerminal; a = parent_[i]) {
    const auto arc = static_cast<std::size_t>(a);
    arcs_[arc ^ 1U].residual += bottleneck;
    arcs_[arc].residual -= bottleneck;
    const std::uint32_t up = arcs_[arc].to;
    if (!(arcs_[arc].residual > 0.0)) {
      parent_[i] = kOrphan;
      orphans_.push_back(i);
    }
    i = up;
  }
  terminal_[i] += bottleneck;
  if (!(terminal_[i] < 0.0)) {
    terminal_[i] = 0.0;
    parent_[i] = kOrphan;
    orphans_.push_back(i);
  }
  return bottleneck;
}

void MinCut::adopt(std::uint32_t i) {
  const bool sink_tree = in_sink_tree_[i] != 0;
  constexpr std::int32_t kUnreachable = std::numeric_limits<std::int32_t>::max();
  std::int32_t best_arc = kFree;
  std::int32_t best_depth = kUnreachable;
  for (std::int32_t e = head_[i]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
    const auto a = static_cast<std::size_t>(e);
    // A new parent j must be able to take i's flow: j -> i in the source tree, i -> j in the
    // sink tree.
    if (!(arcs_[sink_tree ? a : a ^ 1U].residual > 0.0)) continue;
    std::uint32_t j = arcs_[a].to;
    if ((in_sink_tree_[j] != 0) != sink_tree || parent_[j] == kFree) continue;
    // Is j still rooted at a terminal? Walk up until a vertex checked in this round.
    std::int32_t d = 0;
    for (;;) {
      if (stamp_[j] == time_) {
        d += depth_[j];
        break;
      }
      const std::int32_t up = parent_[j];
      ++d;
      if (up == kTerminal) {
        stamp_[j] = time_;
        depth_[j] = 1;
        break;
      }
      if (up == kOrphan) {
        d = kUnreachable;
        break;
      }
      j = arcs_[static_cast<std::size_t>(up)].to;
    }
    if (d == kUnreachable) continue;
    if (d < best_depth) {
      best_arc = e;
      best_depth = d;
    }
    // Remember the depths along the path for the next orphans.
    for (j = arcs_[a].to; stamp_[j] != time_; j = arcs_[static_cast<std::size_t>(parent_[j])].to) {
      stamp_[j] = time_;
      depth_[j] = d--;
    }
  }
  if (best_arc != kFree) {
    parent_[i] = best_arc;
    stamp_[i] = time_;
    depth_[i] = best_depth + 1;
    return;
  }
  // No way back to the terminal: i leaves the tree, its children become orphans, and the
  // neighbours that could regrow into it become active.
  parent_[i] = kFree;
  for (std::int32_t e = head_[i]; e >= 0; e = arcs_[static_cast<std::size_t>(e)].next) {
    const auto a = static_cast<std::size_t>(e);
    const std::uint32_t j = arcs_[a].to;
    const std::int32_t up = parent_[j];
    if ((in_sink_tree_[j] != 0) != sink_tree || up == kFree) continue;
    if (arcs_[sink_tree ? a : a ^ 1U].residual > 0.0) set_active(j);
    if (up != kTerminal && up != kOrphan && arcs_[static_cast<std::size_t>(up)].to == i) {
      parent_[j] = kOrphan;
      orphans_.push_back(j);
    }
  }
}

double MinCut::solve() {
  parent_.assign(nodes_, kFree);
  in_sink_tree_.assign(nodes_, 0);
  stamp_.assign(nodes_, 0);
  depth_.assign(nodes_, 0);
  active_.assign(nodes_, 0);
  active_queue_.clear();
  active_head_ = 0;
  orphans_.clear();
  time_ = 0;
  double flow = through_flow_;
  // Only the sink tree is grown at first: the source roots wait for it. In an expansion move
  // most vertices keep their label (a source arc) and few gain (a sink arc); growing the source
  // tree too would fill it with vertices that cannot reach the sink, for nothing. Every augmenting
  // path still reaches the sink tree, which grows over all the vertices that can reach the sink.
  for (std::uint32_t u = 0; u < nodes_; ++u) {
    if (terminal_[u] == 0.0) continue;
    parent_[u] = kTerminal;
    in_sink_tree_[u] = terminal_[u] < 0.0 ? 1 : 0;
    depth_[u] = 1;
    if (terminal_[u] < 0.0) set_active(u);
  }
  std::int32_t current = -1;  // the vertex that found the last path is grown again first
  for (;;) {
    std::int32_t node = -1;
    if (current >= 0) {
      active_[static_cast<std::size_t>(current)] = 0;
      if (parent_[static_cast<std::size_t>(current)] != kFree) node = current;
      current = -1;
    }
    if (node < 0) node = next_active();
    if (node < 0) break;
    const auto i = static_cast<std::uint32_t>(node);
    const std::int32_t middle = grow(i);
    ++time_;
    if (middle < 0) continue;
    // i keeps its active mark so that set_active does not queue it twice.
    active_[i] = 1;
    current = node;
    flow += augment(middle);
    for (std::size_t k = 0; k < orphans_.size(); ++k) adopt(orphans_[k]);
    orphans_.clear();
  }
  // With no active vertex left, the sink tree holds every vertex that can reach the sink: a
  // vertex with a residual arc into the tree was added to it when the tree grew, or re-activated
  // its neighbour when it was freed as an orphan.
  sink_side_.resize(nodes_);
  for (std::uint32_t u = 0; u < nodes_; ++u) {
    sink_side_[u] = parent_[u] != kFree && in_sink_tree_[u] != 0 ? 1 : 0;
  }
  return flow;
}

}  // namespace engrais::findlines
