// Minimum s-t cut of a small directed graph, for the alpha-expansion moves.
//
// Written by hand rather than taken from Boost.Graph: bench_findlines showed Boost's
// boykov_kolmogorov_max_flow on an adjacency_list spending ~45 % of Pearl's time in malloc/free
// (one vector per vertex, property maps and queues rebuilt for every cut) and ~25 % building the
// graph, for cuts of ~25 vertices of which a Pearl call solves ~180. This one keeps flat arrays
// across cuts (no allocation once warm) and runs the same Boykov-Kolmogorov algorithm (search
// trees grown from the terminals and repaired after each augmentation, terminal arcs as one
// residual per vertex), growing the sink tree only until an orphan re-activates the source side
// (see solve()). It replaced a Dinic version on the same arrays: on the dense field's
// ~340-point Pearl calls (~107 cuts each) Dinic spent ~125,000 instructions per cut, mostly in
// its depth-first pushes over ~3 level graphs per cut (callgrind). The tests check it against
// Boost's max-flow on random graphs.
#pragma once

#include <cstdint>
#include <vector>

namespace engrais::findlines {

class MinCut {
 public:
  // Starts a new graph of `nodes` vertices (plus the source and the sink), keeping the buffers.
  void reset(std::uint32_t nodes);

  // Arcs source -> node and node -> sink; non-positive capacities add nothing.
  void add_terminal(std::uint32_t node, double source_capacity, double sink_capacity);

  // Arc from -> to of `capacity` and to -> from of `reverse_capacity` (both >= 0). Inline: an
  // expansion move adds one per neighbour pair in the band.
  void add_edge(std::uint32_t from, std::uint32_t to, double capacity, double reverse_capacity) {
    capacity = capacity > 0.0 ? capacity : 0.0;
    reverse_capacity = reverse_capacity > 0.0 ? reverse_capacity : 0.0;
    if (!(capacity > 0.0 || reverse_capacity > 0.0)) return;
    const auto e = static_cast<std::int32_t>(arcs_.size());
    arcs_.push_back({capacity, to, head_[from]});
    head_[from] = e;
    arcs_.push_back({reverse_capacity, from, head_[to]});
    head_[to] = e + 1;
  }

  // Maximum flow value (= the minimum cut's capacity).
  double solve();

  // After solve(): true when `node` can still reach the sink in the residual graph, i.e. it is
  // on the sink side of every minimum cut that is closest to the sink. This is the same set for
  // every maximum flow, so the answer does not depend on the augmenting order; vertices on
  // neither side (free) report false.
  bool on_sink_side(std::uint32_t node) const { return sink_side_[node] != 0; }

  std::uint32_t nodes() const { return nodes_; }

 private:
  // Parent of a tree vertex: the arc to its parent, or one of these.
  static constexpr std::int32_t kFree = -1;      // in no tree
  static constexpr std::int32_t kTerminal = -2;  // a root: joined to the source or the sink
  static constexpr std::int32_t kOrphan = -3;    // lost its parent arc in the last augmentation

  void set_active(std::uint32_t node);
  std::int32_t next_active();
  // Grows the tree of `node` by one layer; returns an arc from the source tree to the sink tree
  // (tail in S, head in T), or -1.
  std::int32_t grow(std::uint32_t node);
  double augment(std::int32_t middle);  // returns the flow pushed
  void adopt(std::uint32_t orphan);

  struct Arc {
    double residual;
    std::uint32_t to;
    std::int32_t next;  // next arc of the same tail, -1 at the end
  };
  std::uint32_t nodes_ = 0;
  double through_flow_ = 0.0;       // source -> node -> sink flow taken out by add_terminal
  std::vector<double> terminal_;    // residual source -> node (> 0) or node -> sink (< 0)
  std::vector<std::int32_t> head_;  // first arc of each vertex, -1 when none
  std::vector<Arc> arcs_;           // arc e and its reverse are e and e ^ 1
  // The two search trees (Boykov and Kolmogorov 2004), kept as flat arrays per vertex.
  std::vector<std::int32_t> parent_;
  std::vector<char> in_sink_tree_;
  std::vector<std::int32_t> stamp_, depth_;  // when a vertex's depth was last known correct
  std::int32_t time_ = 0;
  std::vector<char> active_;
  std::vector<std::uint32_t> active_queue_;
  std::size_t active_head_ = 0;
  std::vector<std::uint32_t> orphans_;
  std::vector<char> sink_side_;
};

}  // namespace engrais::findlines
