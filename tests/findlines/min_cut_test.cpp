// MinCut against Boost.Graph's Boykov-Kolmogorov max-flow, the library it replaces in the
// alpha-expansion: same flow value and same sink side on random graphs shaped like expansion
// moves (terminal arcs on one side per vertex, sparse pairwise arcs) and on denser ones.
#include <gtest/gtest.h>

// GCC 12 reports a false -Wmaybe-uninitialized inside Boost.Graph's edge iterators.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#pragma GCC diagnostic pop
#include <random>
#include <vector>

#include "engrais/findlines/min_cut.hpp"

using engrais::findlines::MinCut;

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

struct Arc {
  std::uint32_t from, to;
  double capacity;
};

struct Reference {
  double flow = 0.0;
  std::vector<bool> sink_side;
};

// Boost's answer: the flow, and the vertices left in the sink tree (white).
Reference boost_min_cut(std::uint32_t nodes, const std::vector<Arc>& arcs) {
  Graph g;
  for (std::uint32_t i = 0; i < nodes + 2; ++i) boost::add_vertex(g);
  for (const auto& a : arcs) {
    const auto e = boost::add_edge(a.from, a.to, g).first;
    const auto r = boost::add_edge(a.to, a.from, g).first;
    boost::put(boost::edge_capacity, g, e, a.capacity);
    boost::put(boost::edge_capacity, g, r, 0.0);
    boost::put(boost::edge_reverse, g, e, r);
    boost::put(boost::edge_reverse, g, r, e);
  }
  Reference ref;
  ref.flow = boost::boykov_kolmogorov_max_flow(g, nodes, nodes + 1);
  const auto color = boost::get(boost::vertex_color, g);
  for (std::uint32_t i = 0; i < nodes; ++i) {
    ref.sink_side.push_back(boost::get(color, i) ==
                            boost::color_traits<boost::default_color_type>::white());
  }
  return ref;
}

}  // namespace

TEST(MinCut, MatchesBoostBoykovKolmogorovOnRandomGraphs) {
  std::mt19937_64 rng(5);
  MinCut cut;  // one object for every trial: reuse must not leak state between graphs
  for (int trial = 0; trial < 300; ++trial) {
    const auto nodes = static_cast<std::uint32_t>(2 + trial % 60);
    const double density = trial % 3 == 0 ? 0.5 : 3.0 / nodes;
    std::uniform_real_distribution<double> unit(0.0, 1.0), cap(0.0, 4.0);
    std::vector<Arc> arcs;
    cut.reset(nodes);
    for (std::uint32_t i = 0; i < nodes; ++i) {
      // One terminal arc per vertex, like an expansion's net unary cost; some have none.
      const double net = cap(rng) - 2.0;
      if (net > 0.5) {
        arcs.push_back({nodes, i, net});
        cut.add_terminal(i, net, 0.0);
      } else if (net < -0.5) {
        arcs.push_back({i, nodes + 1, -net});
        cut.add_terminal(i, 0.0, -net);
      }
      for (std::uint32_t j = 0; j < nodes; ++j) {
        if (j == i || unit(rng) >= density) continue;
        const double c = cap(rng);
        arcs.push_back({i, j, c});
        cut.add_edge(i, j, c, 0.0);
      }
    }
    const Reference ref = boost_min_cut(nodes, arcs);
    EXPECT_NEAR(cut.solve(), ref.flow, 1e-9) << "trial " << trial;
    for (std::uint32_t i = 0; i < nodes; ++i) {
      EXPECT_EQ(cut.on_sink_side(i), ref.sink_side[i]) << "trial " << trial << " node " << i;
    }
  }
}

TEST(MinCut, VertexWithBothTerminalArcsPassesTheSmallerStraightThrough) {
  MinCut cut;
  cut.reset(1);
  cut.add_terminal(0, 3.0, 1.0);
  EXPECT_DOUBLE_EQ(cut.solve(), 1.0);
  EXPECT_FALSE(cut.on_sink_side(0));  // the sink arc is saturated, the source one is not
  cut.reset(1);
  cut.add_terminal(0, 1.0, 3.0);
  EXPECT_DOUBLE_EQ(cut.solve(), 1.0);
  EXPECT_TRUE(cut.on_sink_side(0));
}

TEST(MinCut, ChainIsCutAtItsWeakestArc) {
  MinCut cut;
  cut.reset(3);
  cut.add_terminal(0, 5.0, 0.0);
  cut.add_edge(0, 1, 4.0, 0.0);
  cut.add_edge(1, 2, 0.5, 0.0);
  cut.add_terminal(2, 0.0, 5.0);
  EXPECT_DOUBLE_EQ(cut.solve(), 0.5);
  EXPECT_FALSE(cut.on_sink_side(0));
  EXPECT_FALSE(cut.on_sink_side(1));
  EXPECT_TRUE(cut.on_sink_side(2));
}

TEST(MinCut, EmptyGraphHasNoFlowAndNothingOnTheSinkSide) {
  MinCut cut;
  cut.reset(4);
  cut.add_edge(0, 1, 1.0, 1.0);
  EXPECT_EQ(cut.solve(), 0.0);
  for (std::uint32_t i = 0; i < 4; ++i) EXPECT_FALSE(cut.on_sink_side(i));
}
