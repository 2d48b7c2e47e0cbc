#pragma once
// Broad phase: a uniform grid rebuilt every step by counting sort (O(N), deterministic order).
// The cell size is the largest bounding diameter, so every pair whose bounding circles overlap lies in
// neighbouring cells.
#include <cstdint>
#include <vector>

#include "dem/particles.hpp"

namespace talus::dem {

struct Grid {
  Vec2 origin;
  double cell = 1;
  int nx = 0;
  int ny = 0;
  std::vector<std::uint32_t> cell_start;  // size nx*ny + 1
  std::vector<std::uint32_t> items;       // particle indices grouped by cell, ascending within a cell
  std::vector<std::uint32_t> cell_of;     // cell of each particle
};

void build_grid(const Particles& p, Grid& g);

// Indices j > i whose bounding circles overlap particle i's, ascending.
void neighbours_above(const Particles& p, const Grid& g, std::uint32_t i, std::vector<std::uint32_t>& out);

}  // namespace talus::dem
