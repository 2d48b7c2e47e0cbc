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

// `margin` (m) enlarges the cell so that pairs up to `margin` apart are found as well.
void build_grid(const Particles& p, Grid& g, double margin = 0.0);

// Indices j > i whose bounding circles, enlarged by `margin` in total, overlap particle i's; ascending.
void neighbours_above(const Particles& p, const Grid& g, std::uint32_t i, std::vector<std::uint32_t>& out,
                      double margin = 0.0);

// Verlet list: the pairs whose bounding circles are within `skin` of touching, kept until some
// particle has moved by more than skin / 2 since the list was built (then no pair that was farther
// apart than the skin can have come into contact). Bounding circles are centred on the centroid, so
// rotation does not invalidate the list.
struct NeighbourList {
  std::vector<std::uint32_t> start;  // size n + 1: neighbours of i are j[start[i] .. start[i + 1])
  std::vector<std::uint32_t> j;      // ascending for each i, all > i
  // The same pairs seen from their upper particle: the pairs (i, k), i < k, of particle k are the pair
  // indices (into j) below_pair[below_start[k] .. below_start[k + 1]), ascending, i.e. by ascending i.
  std::vector<std::uint32_t> below_start;
  std::vector<std::uint32_t> below_pair;
  std::vector<Vec2> built_at;     // centroids when the list was built
  std::vector<std::int64_t> ids;  // ids when the list was built (a topology change forces a rebuild)
  double skin = 0;
  std::int64_t builds = 0;
};

bool needs_rebuild(const Particles& p, const NeighbourList& nl);
// needs_rebuild restricted to the particles [begin, end), for a list built for as many particles as p has.
bool moved_beyond_skin(const Particles& p, const NeighbourList& nl, std::size_t begin, std::size_t end);
// Builds the list (parallel over blocks of particles; the same list at any thread count).
void build_neighbour_list(const Particles& p, Grid& g, NeighbourList& nl, double skin);

// Bounds of `nblocks` blocks of particles with about the same number of particles plus listed pairs each
// (the work of contact detection): block b is [bounds[b], bounds[b + 1]). Even blocks if the list does not
// match the n particles.
void split_by_work(const NeighbourList& nl, std::size_t n, int nblocks, std::vector<std::uint32_t>& bounds);

}  // namespace talus::dem
