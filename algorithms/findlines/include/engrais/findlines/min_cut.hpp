// Minimum s-t cut of a small directed graph, for the alpha-expansion moves.
//
// Written by hand rather than taken from Boost.Graph: bench_findlines showed Boost's
// boykov_kolmogorov_max_flow on an adjacency_list spending ~45 % of Pearl's time in malloc/free
// (one vector per vertex, property maps and queues rebuilt for every cut) and ~25 % building the
// graph, for cuts of ~25 vertices of which a Pearl call solves ~180. This one keeps flat edge
// arrays across cuts (no allocation once warm) and runs Dinic's algorithm, simpler to get right
// than Boykov-Kolmogorov's search-tree reuse (a flat-array BK was not tried). Pearl's median
// fell from 1.7 to 0.43 ms with this and the pruning in alpha_expansion.cpp. The terminal arcs are
// kept as one residual per vertex (as Boykov-Kolmogorov's code does), and the two-arc paths source
// -> u -> v -> sink are saturated before the first level graph. The tests check it against Boost's
// max-flow on random graphs.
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

  // Arc from -> to of `capacity` and to -> from of `reverse_capacity` (both >= 0).
  void add_edge(std::uint32_t from, std::uint32_t to, double capacity, double reverse_capacity);

  // Maximum flow value (= the minimum cut's capacity).
  double solve();

  // After solve(): true when `node` can still reach the sink in the residual graph, i.e. it is
  // on the sink side of every minimum cut that is closest to the sink. This is the same set for
  // every maximum flow, so the answer does not depend on the augmenting order; vertices on
  // neither side (free) report false.
  bool on_sink_side(std::uint32_t node) const { return sink_side_[node] != 0; }

  std::uint32_t nodes() const { return nodes_; }

 private:
  double push_direct();
  bool build_levels();
  double push(std::uint32_t node, double limit);
  void mark_sink_side(std::vector<char>& out);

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
  std::vector<std::int32_t> level_, current_;
  std::int32_t sink_level_ = -1;  // level of the vertices next to the sink in this phase
  std::vector<std::uint32_t> queue_;
  std::vector<char> reaches_sink_;  // before any flow
  std::vector<char> sink_side_;
};

}  // namespace engrais::findlines
