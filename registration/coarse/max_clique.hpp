#pragma once
// Maximum clique of an undirected graph: exact branch and bound with bitset greedy-colouring
// bounds (Tomita & Seki 2003 "MCQ"; San Segundo et al. 2011 "BBMC" bit-parallel form), searched
// vertex by vertex in degeneracy order with core-number pruning (Rossi et al. 2015, "Parallel
// maximum clique algorithms with applications to network analysis", SIAM J. Sci. Comput., the
// PMC algorithm TEASER++ uses): a vertex of core number k lies in no clique larger than k + 1, so
// vertices with core + 1 <= the best clique so far are never expanded, and a vertex only looks at
// neighbours later in the degeneracy order (at most its core number of them).
//
// Adjacency is held as one bit matrix (n^2 / 8 bytes: 3 MB for 5000 vertices), vertices renamed
// by reverse degeneracy order, so candidate sets are bit rows ANDed together and the colouring
// meets the dense core first. A greedy clique per vertex (PMC's heuristic) gives the first lower
// bound. If the exact search
// spends its node budget, the best clique found so far is returned with exact = false: still a
// clique (every pair consistent), only perhaps not the largest.

#include <cstdint>
#include <utility>
#include <vector>

namespace georeg::registration {

/// Undirected simple graph in compressed rows: neighbours of v are adj[offsets[v] .. offsets[v+1]),
/// sorted ascending, no self loops, each edge stored in both rows.
struct Graph {
  std::vector<std::uint64_t> offsets{0};
  std::vector<std::uint32_t> adj;

  std::size_t num_vertices() const { return offsets.size() - 1; }
  std::size_t degree(std::uint32_t v) const { return offsets[v + 1] - offsets[v]; }
  const std::uint32_t* begin(std::uint32_t v) const { return adj.data() + offsets[v]; }
  const std::uint32_t* end(std::uint32_t v) const { return adj.data() + offsets[v + 1]; }
  bool has_edge(std::uint32_t u, std::uint32_t v) const;  ///< binary search in u's row

  /// From an edge list (each edge once or twice, any order; duplicates and self loops dropped).
  static Graph from_edges(std::size_t num_vertices, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges);
};

/// Core number of every vertex and a degeneracy order (Batagelj & Zaversnik 2003, O(V + E) bucket
/// peeling): order[0] is peeled first; each vertex has at most core[v] neighbours after it.
void core_decomposition(const Graph& g, std::vector<std::uint32_t>& core, std::vector<std::uint32_t>& order);

struct MaxCliqueOptions {
  std::uint64_t max_branch_nodes = 2'000'000;  ///< exact-search budget (branch-and-bound nodes)
};

struct MaxCliqueResult {
  std::vector<std::uint32_t> clique;  ///< vertex ids, ascending
  bool exact = false;                 ///< proven maximum
  std::uint64_t branch_nodes = 0;
  std::uint32_t max_core = 0;         ///< degeneracy of the graph (max clique <= max_core + 1)
};

MaxCliqueResult maximum_clique(const Graph& g, const MaxCliqueOptions& options = {});

}  // namespace georeg::registration
