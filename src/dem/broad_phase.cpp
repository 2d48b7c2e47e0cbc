#include "dem/broad_phase.hpp"

#include <algorithm>
#include <cmath>

#include "dem/blocks.hpp"

namespace talus::dem {

void build_grid(const Particles& p, Grid& g, double margin) {
  const std::size_t n = p.size_n();
  g.cell_of.resize(n);
  if (n == 0) {
    g.nx = g.ny = 0;
    g.cell_start.assign(1, 0);
    g.items.clear();
    return;
  }
  Vec2 lo = p.position[0];
  Vec2 hi = p.position[0];
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo.x = std::min(lo.x, p.position[i].x);
    lo.y = std::min(lo.y, p.position[i].y);
    hi.x = std::max(hi.x, p.position[i].x);
    hi.y = std::max(hi.y, p.position[i].y);
    rmax = std::max(rmax, p.radius[i]);
  }
  g.cell = std::max(2.0 * rmax + margin, 1e-300);
  // A particle that flew far away must not blow the grid up: cap the cell count at about 4 N.
  const double span = std::max(hi.x - lo.x, hi.y - lo.y);
  const double cap = 2.0 * std::sqrt(static_cast<double>(n)) + 1.0;
  if (span / g.cell > cap) g.cell = span / cap;
  g.origin = lo;
  g.nx = static_cast<int>((hi.x - lo.x) / g.cell) + 1;
  g.ny = static_cast<int>((hi.y - lo.y) / g.cell) + 1;
  const std::size_t ncell = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  g.cell_start.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(static_cast<int>((p.position[i].x - lo.x) / g.cell), g.nx - 1);
    const int cy = std::min(static_cast<int>((p.position[i].y - lo.y) / g.cell), g.ny - 1);
    g.cell_of[i] = static_cast<std::uint32_t>(cy * g.nx + cx);
    ++g.cell_start[g.cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.items.resize(n);
  std::vector<std::uint32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) g.items[fill[g.cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

void neighbours_above(const Particles& p, const Grid& g, std::uint32_t i, std::vector<std::uint32_t>& out,
                      double margin) {
  out.clear();
  const int c = static_cast<int>(g.cell_of[i]);
  const int cx = c % g.nx;
  const int cy = c / g.nx;
  const Vec2 xi = p.position[i];
  const double ri = p.radius[i];
  for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, g.ny - 1); ++y) {
    for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, g.nx - 1); ++x) {
      const std::size_t cell = static_cast<std::size_t>(y * g.nx + x);
      for (std::uint32_t k = g.cell_start[cell]; k < g.cell_start[cell + 1]; ++k) {
        const std::uint32_t j = g.items[k];
        if (j <= i) continue;
        const double rr = ri + p.radius[j] + margin;
        if (length_squared(p.position[j] - xi) < rr * rr) out.push_back(j);
      }
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace talus::dem

namespace talus::dem {
namespace {

// The pairs above every particle (neighbours_above), found per block in parallel and concatenated in block
// order: the list is the one a serial loop over the particles builds.
void find_pairs(const Particles& p, const Grid& g, NeighbourList& nl) {
  const std::size_t n = p.size_n();
  const int nb = omp_get_max_threads();
  std::vector<std::vector<std::uint32_t>> found(static_cast<std::size_t>(nb));
  std::vector<std::size_t> offset(static_cast<std::size_t>(nb) + 1, 0);
  nl.start.assign(n + 1, 0);
#pragma omp parallel num_threads(nb)
  {
    std::vector<std::uint32_t> near;
    for_my_blocks(nb, [&](int b) {
      auto& mine = found[static_cast<std::size_t>(b)];
      for (std::size_t i = even_bound(n, b, nb); i < even_bound(n, b + 1, nb); ++i) {
        neighbours_above(p, g, static_cast<std::uint32_t>(i), near, nl.skin);
        mine.insert(mine.end(), near.begin(), near.end());
        nl.start[i + 1] = static_cast<std::uint32_t>(mine.size());  // block-local until the copy below
      }
    });
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t b = 0; b < found.size(); ++b) offset[b + 1] = offset[b] + found[b].size();
      nl.j.resize(offset.back());
    }
    for_my_blocks(nb, [&](int b) {
      const auto& mine = found[static_cast<std::size_t>(b)];
      const std::size_t at = offset[static_cast<std::size_t>(b)];
      std::copy(mine.begin(), mine.end(), nl.j.begin() + static_cast<std::ptrdiff_t>(at));
      for (std::size_t i = even_bound(n, b, nb); i < even_bound(n, b + 1, nb); ++i)
        nl.start[i + 1] += static_cast<std::uint32_t>(at);
    });
  }
}

// The transposed list (below_start, below_pair) by a counting sort of the pairs on their upper particle;
// pairs are visited in ascending order, so each particle's pairs stay ascending.
void index_pairs_by_upper(std::size_t n, NeighbourList& nl) {
  nl.below_start.assign(n + 1, 0);
  for (std::uint32_t k : nl.j) ++nl.below_start[k + 1];
  for (std::size_t k = 0; k < n; ++k) nl.below_start[k + 1] += nl.below_start[k];
  nl.below_pair.resize(nl.j.size());
  std::vector<std::uint32_t> fill(nl.below_start.begin(), nl.below_start.end() - 1);
  for (std::size_t q = 0; q < nl.j.size(); ++q)
    nl.below_pair[fill[nl.j[q]]++] = static_cast<std::uint32_t>(q);
}

}  // namespace

bool needs_rebuild(const Particles& p, const NeighbourList& nl) {
  return nl.ids.size() != p.size_n() || moved_beyond_skin(p, nl, 0, p.size_n());
}

bool moved_beyond_skin(const Particles& p, const NeighbourList& nl, std::size_t begin, std::size_t end) {
  const double limit2 = 0.25 * nl.skin * nl.skin;
  for (std::size_t i = begin; i < end; ++i) {
    if (nl.ids[i] != p.id[i] || length_squared(p.position[i] - nl.built_at[i]) > limit2) return true;
  }
  return false;
}

void build_neighbour_list(const Particles& p, Grid& g, NeighbourList& nl, double skin) {
  build_grid(p, g, skin);
  nl.skin = skin;
  find_pairs(p, g, nl);
  index_pairs_by_upper(p.size_n(), nl);
  nl.built_at = p.position;
  nl.ids = p.id;
  ++nl.builds;
}

void split_by_work(const NeighbourList& nl, std::size_t n, int nblocks, std::vector<std::uint32_t>& bounds) {
  bounds.assign(static_cast<std::size_t>(nblocks) + 1, 0);
  const bool listed = nl.start.size() == n + 1;
  // Work before particle i: its index plus the pairs listed before it (both non-decreasing in i).
  auto work = [&](std::size_t i) { return i + (listed ? std::size_t{nl.start[i]} : 0); };
  const std::size_t total = work(n);
  for (int b = 1; b <= nblocks; ++b) {
    const std::size_t target = total * static_cast<std::size_t>(b) / static_cast<std::size_t>(nblocks);
    std::size_t lo = 0;
    std::size_t hi = n;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (work(mid) < target) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    bounds[static_cast<std::size_t>(b)] = static_cast<std::uint32_t>(lo);
  }
}

}  // namespace talus::dem
