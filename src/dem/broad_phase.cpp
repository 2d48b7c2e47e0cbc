#include "dem/broad_phase.hpp"

#include <algorithm>
#include <cmath>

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

bool needs_rebuild(const Particles& p, const NeighbourList& nl) {
  if (nl.ids != p.id) return true;
  const double limit2 = 0.25 * nl.skin * nl.skin;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (length_squared(p.position[i] - nl.built_at[i]) > limit2) return true;
  }
  return false;
}

void build_neighbour_list(const Particles& p, Grid& g, NeighbourList& nl, double skin) {
  build_grid(p, g, skin);
  const std::size_t n = p.size_n();
  nl.skin = skin;
  nl.start.assign(n + 1, 0);
  nl.j.clear();
  std::vector<std::uint32_t> near;
  for (std::size_t i = 0; i < n; ++i) {
    neighbours_above(p, g, static_cast<std::uint32_t>(i), near, skin);
    nl.j.insert(nl.j.end(), near.begin(), near.end());
    nl.start[i + 1] = static_cast<std::uint32_t>(nl.j.size());
  }
  nl.built_at = p.position;
  nl.ids = p.id;
  ++nl.builds;
}

}  // namespace talus::dem
