#pragma once
// Contiguous blocks of particle indices: how the parallel phases of a step split their loops. A phase
// either writes per-particle results or fills one buffer per block, and buffers are concatenated in block
// order, so results never depend on the number of blocks or threads.
#include <omp.h>

#include <cstddef>

namespace talus::dem {

// Start of block b of `nblocks` near-equal blocks of [0, n); block b is [even_bound(b), even_bound(b + 1)).
inline std::size_t even_bound(std::size_t n, int b, int nblocks) {
  return n * static_cast<std::size_t>(b) / static_cast<std::size_t>(nblocks);
}

// Runs f(b) for the blocks this thread owns (its number, plus multiples of the team size), so that every
// block is done exactly once even when the team is smaller than the number of blocks.
template <class F>
void for_my_blocks(int nblocks, F&& f) {
  for (int b = omp_get_thread_num(); b < nblocks; b += omp_get_num_threads()) f(b);
}

}  // namespace talus::dem
