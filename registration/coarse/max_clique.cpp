#include "registration/coarse/max_clique.hpp"

#include <algorithm>
#include <numeric>

namespace georeg::registration {

bool Graph::has_edge(std::uint32_t u, std::uint32_t v) const { return std::binary_search(begin(u), end(u), v); }

Graph Graph::from_edges(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  std::vector<std::uint64_t> deg(n + 1, 0);
  for (const auto& [u, v] : edges) {
    if (u == v) continue;
    ++deg[u + 1];
    ++deg[v + 1];
  }
  Graph g;
  g.offsets.assign(n + 1, 0);
  std::partial_sum(deg.begin(), deg.end(), g.offsets.begin());
  g.adj.resize(g.offsets[n]);
  std::vector<std::uint64_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (const auto& [u, v] : edges) {
    if (u == v) continue;
    g.adj[fill[u]++] = v;
    g.adj[fill[v]++] = u;
  }
  // Sort rows and drop duplicates, compacting in place.
  std::uint64_t out = 0;
  for (std::size_t v = 0; v < n; ++v) {
    auto first = g.adj.begin() + static_cast<std::ptrdiff_t>(g.offsets[v]);
    auto last = g.adj.begin() + static_cast<std::ptrdiff_t>(g.offsets[v + 1]);
    std::sort(first, last);
    last = std::unique(first, last);
    const std::uint64_t begin = out;
    for (auto it = first; it != last; ++it) g.adj[out++] = *it;
    g.offsets[v] = begin;
  }
  // Writing at `out` never overtakes reading: out <= the old start of row v, and row v's old end
  // offsets[v + 1] is only overwritten at the next step, after it was read.
  g.offsets[n] = out;
  g.adj.resize(out);
  return g;
}

void core_decomposition(const Graph& g, std::vector<std::uint32_t>& core, std::vector<std::uint32_t>& order) {
  const std::uint32_t n = static_cast<std::uint32_t>(g.num_vertices());
  core.assign(n, 0);
  order.assign(n, 0);
  if (n == 0) return;
  std::uint32_t max_deg = 0;
  for (std::uint32_t v = 0; v < n; ++v) {
    core[v] = static_cast<std::uint32_t>(g.degree(v));
    max_deg = std::max(max_deg, core[v]);
  }
  // Bucket sort by degree: bin[d] = first position of degree d in `vert`.
  std::vector<std::uint32_t> bin(max_deg + 2, 0), pos(n), vert(n);
  for (std::uint32_t v = 0; v < n; ++v) ++bin[core[v] + 1];
  std::partial_sum(bin.begin(), bin.end(), bin.begin());
  {
    std::vector<std::uint32_t> next(bin.begin(), bin.end() - 1);
    for (std::uint32_t v = 0; v < n; ++v) {
      pos[v] = next[core[v]]++;
      vert[pos[v]] = v;
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t v = vert[i];
    order[i] = v;
    for (const std::uint32_t* it = g.begin(v); it != g.end(v); ++it) {
      const std::uint32_t u = *it;
      if (core[u] > core[v]) {
        // Move u to the front of its bucket, then shrink its degree by one.
        const std::uint32_t du = core[u], pu = pos[u], pw = bin[du], w = vert[pw];
        if (u != w) {
          vert[pu] = w;
          pos[w] = pu;
          vert[pw] = u;
          pos[u] = pw;
        }
        ++bin[du];
        --core[u];
      }
    }
  }
}

namespace {

using Word = std::uint64_t;

inline bool any_bit(const Word* x, std::size_t w) {
  for (std::size_t i = 0; i < w; ++i)
    if (x[i]) return true;
  return false;
}

// Bit-parallel branch and bound (San Segundo et al. 2011) over the whole graph, vertices renamed
// by rank = reverse degeneracy order (rank 0 = last peeled, in the densest core), which is also
// the colouring order: dense vertices are coloured first, so few colours are needed.
class BitClique {
 public:
  BitClique(const Graph& g, const std::vector<std::uint32_t>& rank_of, std::size_t max_depth)
      : n_(g.num_vertices()), w_((n_ + 63) / 64), rows_(n_ * w_, 0) {
    for (std::uint32_t v = 0; v < n_; ++v) {
      Word* row = rows_.data() + static_cast<std::size_t>(rank_of[v]) * w_;
      for (const std::uint32_t* a = g.begin(v); a != g.end(v); ++a) row[rank_of[*a] / 64] |= Word(1) << (rank_of[*a] % 64);
    }
    levels_.assign((max_depth + 2) * w_, 0);
    order_.assign((max_depth + 2) * n_, 0);
    colour_.assign((max_depth + 2) * n_, 0);
    scratch_u_.assign(w_, 0);
    scratch_q_.assign(w_, 0);
    current_.reserve(max_depth + 1);
  }

  std::size_t words() const { return w_; }
  const Word* row(std::uint32_t r) const { return rows_.data() + static_cast<std::size_t>(r) * w_; }

  /// Largest clique containing `anchor` (a rank) within candidates P (ranks, w words); updates
  /// best / best_clique (ranks) when it beats `best`.
  void search(std::uint32_t anchor, const Word* P, std::size_t& best, std::vector<std::uint32_t>& best_clique,
              std::uint64_t& nodes, std::uint64_t budget, bool& exhausted) {
    std::copy(P, P + w_, levels_.data());
    current_.assign(1, anchor);
    best_ = &best;
    best_clique_ = &best_clique;
    nodes_ = &nodes;
    budget_ = budget;
    exhausted_ = &exhausted;
    expand(0);
  }

 private:
  // Greedy sequential colouring of P (Tomita & Seki 2003, MCQ): vertices listed by colour class;
  // colour[k] bounds the size of any clique within order[0..k].
  std::size_t colour_sort(const Word* P, std::uint32_t* order, std::uint32_t* colour) {
    std::size_t count = 0;
    std::uint32_t k = 0;
    Word* U = scratch_u_.data();
    Word* Q = scratch_q_.data();
    std::copy(P, P + w_, U);
    while (any_bit(U, w_)) {
      ++k;
      std::copy(U, U + w_, Q);
      for (std::size_t i = 0; i < w_; ++i) {
        while (Q[i]) {
          const int b = __builtin_ctzll(Q[i]);
          const std::size_t v = i * 64 + static_cast<std::size_t>(b);
          Q[i] &= Q[i] - 1;
          U[i] &= ~(Word(1) << b);
          const Word* r = row(static_cast<std::uint32_t>(v));
          for (std::size_t j = i; j < w_; ++j) Q[j] &= ~r[j];
          order[count] = static_cast<std::uint32_t>(v);
          colour[count] = k;
          ++count;
        }
      }
    }
    return count;
  }

  void expand(std::size_t depth) {
    if (++*nodes_ > budget_) {
      *exhausted_ = true;
      return;
    }
    Word* P = levels_.data() + depth * w_;
    Word* NP = P + w_;
    std::uint32_t* order = order_.data() + depth * n_;
    std::uint32_t* colour = colour_.data() + depth * n_;
    const std::size_t count = colour_sort(P, order, colour);
    for (std::size_t k = count; k-- > 0;) {
      if (current_.size() + colour[k] <= *best_) return;
      const std::uint32_t v = order[k];
      const Word* r = row(v);
      bool empty = true;
      for (std::size_t i = 0; i < w_; ++i) {
        NP[i] = P[i] & r[i];
        empty &= NP[i] == 0;
      }
      current_.push_back(v);
      if (empty) {
        if (current_.size() > *best_) {
          *best_ = current_.size();
          *best_clique_ = current_;
        }
      } else {
        expand(depth + 1);
        if (*exhausted_) return;
      }
      current_.pop_back();
      P[v / 64] &= ~(Word(1) << (v % 64));
    }
  }

  std::size_t n_, w_;
  std::vector<Word> rows_, levels_, scratch_u_, scratch_q_;
  std::vector<std::uint32_t> order_, colour_, current_;
  std::size_t* best_ = nullptr;
  std::vector<std::uint32_t>* best_clique_ = nullptr;
  std::uint64_t* nodes_ = nullptr;
  std::uint64_t budget_ = 0;
  bool* exhausted_ = nullptr;
};

}  // namespace

MaxCliqueResult maximum_clique(const Graph& g, const MaxCliqueOptions& options) {
  MaxCliqueResult result;
  const std::uint32_t n = static_cast<std::uint32_t>(g.num_vertices());
  if (n == 0) {
    result.exact = true;
    return result;
  }
  std::vector<std::uint32_t> core, order;
  core_decomposition(g, core, order);
  result.max_core = *std::max_element(core.begin(), core.end());
  // rank = position in reverse peeling order; vertex_of[rank] = vertex.
  std::vector<std::uint32_t> rank_of(n), vertex_of(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    vertex_of[i] = order[n - 1 - i];
    rank_of[order[n - 1 - i]] = i;
  }
  BitClique bb(g, rank_of, result.max_core + 1);
  const std::size_t w = bb.words();
  std::vector<Word> P(w), eligible(w, 0);

  // Vertices that can still be in a clique larger than `best` (core >= best), as a rank bitset.
  std::size_t best = 0;
  std::vector<std::uint32_t> best_clique;
  auto restrict_to_core = [&](std::size_t min_core) {
    std::fill(eligible.begin(), eligible.end(), 0);
    for (std::uint32_t r = 0; r < n; ++r)
      if (core[vertex_of[r]] >= min_core) eligible[r / 64] |= Word(1) << (r % 64);
  };

  // PMC heuristic: from each vertex, repeatedly take the densest (lowest-rank) candidate adjacent
  // to everything taken so far.
  restrict_to_core(0);
  std::vector<std::uint32_t> clique;
  for (std::uint32_t r = 0; r < n; ++r) {
    if (core[vertex_of[r]] + 1 <= best) continue;
    const Word* row = bb.row(r);
    for (std::size_t i = 0; i < w; ++i) P[i] = row[i] & eligible[i];
    clique.assign(1, r);
    for (;;) {
      std::size_t i = 0;
      while (i < w && P[i] == 0) ++i;
      if (i == w) break;
      const std::uint32_t u = static_cast<std::uint32_t>(i * 64 + __builtin_ctzll(P[i]));
      clique.push_back(u);
      const Word* ru = bb.row(u);
      for (std::size_t j = 0; j < w; ++j) P[j] &= ru[j];
    }
    if (clique.size() > best) {
      best = clique.size();
      best_clique = clique;
      restrict_to_core(best);
    }
  }

  // Exact search: a clique is found from its member of largest rank (earliest peeled), among that
  // vertex's neighbours of smaller rank, of which there are at most its core number.
  bool exhausted = false;
  for (std::uint32_t r = 0; r < n && !exhausted; ++r) {
    if (core[vertex_of[r]] + 1 <= best) continue;
    const Word* row = bb.row(r);
    std::size_t count = 0;
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t lo = i * 64;
      Word lower = lo + 64 <= r ? ~Word(0) : (lo >= r ? Word(0) : (Word(1) << (r - lo)) - 1);
      P[i] = row[i] & eligible[i] & lower;
      count += static_cast<std::size_t>(__builtin_popcountll(P[i]));
    }
    if (count + 1 <= best) continue;
    const std::size_t before = best;
    bb.search(r, P.data(), best, best_clique, result.branch_nodes, options.max_branch_nodes, exhausted);
    if (best > before) restrict_to_core(best);
  }
  result.exact = !exhausted;
  result.clique.clear();
  for (std::uint32_t r : best_clique) result.clique.push_back(vertex_of[r]);
  std::sort(result.clique.begin(), result.clique.end());
  return result;
}

}  // namespace georeg::registration
