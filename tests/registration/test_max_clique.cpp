// Maximum clique of the pairwise-consistency graph (registration/coarse/max_clique.hpp): core
// numbers and the clique of a small graph by hand, and exact cliques against brute force.

#include "registration/coarse/max_clique.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

using namespace georeg::registration;

TEST(MaxClique, FindsTheCoreNumbersAndTheMaximumCliqueOfASmallGraph) {
  // A 4-clique {0,1,2,3}, a triangle {3,4,5} sharing vertex 3, and a pendant vertex 6 on 5.
  const Graph g = Graph::from_edges(7, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}, {3, 4}, {4, 5}, {5, 3}, {5, 6}, {6, 5}});
  std::vector<std::uint32_t> core, order;
  core_decomposition(g, core, order);
  EXPECT_EQ(core, (std::vector<std::uint32_t>{3, 3, 3, 3, 2, 2, 1}));
  const MaxCliqueResult r = maximum_clique(g);
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.clique, (std::vector<std::uint32_t>{0, 1, 2, 3}));
}

TEST(MaxClique, MatchesBruteForceOnRandomGraphs) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const std::uint32_t n = 16;
    const double density = 0.2 + 0.05 * (trial % 12);
    std::bernoulli_distribution edge(density);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    std::vector<std::uint32_t> adj(n, 0);  // bit masks
    for (std::uint32_t u = 0; u < n; ++u)
      for (std::uint32_t v = u + 1; v < n; ++v)
        if (edge(rng)) {
          edges.emplace_back(u, v);
          adj[u] |= 1u << v;
          adj[v] |= 1u << u;
        }
    std::size_t best = 0;
    for (std::uint32_t s = 1; s < (1u << n); ++s) {
      bool clique = true;
      for (std::uint32_t v = 0; v < n && clique; ++v)
        if (s >> v & 1u) clique = ((s & ~(1u << v)) & ~adj[v]) == 0;
      if (clique) best = std::max<std::size_t>(best, __builtin_popcount(s));
    }
    const Graph g = Graph::from_edges(n, edges);
    const MaxCliqueResult r = maximum_clique(g);
    ASSERT_TRUE(r.exact);
    EXPECT_EQ(r.clique.size(), best) << "trial " << trial;
    for (std::size_t x = 0; x < r.clique.size(); ++x)
      for (std::size_t y = x + 1; y < r.clique.size(); ++y) EXPECT_TRUE(g.has_edge(r.clique[x], r.clique[y]));
  }
}
