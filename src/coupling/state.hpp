#pragma once
// The breakage bookkeeping of a Crusher that outlives a check: with it, a run restored from a checkpoint
// continues exactly (the FE models are a cache: rebuilt from the particles' shapes, they come out the
// same).
#include <cstdint>
#include <utility>
#include <vector>

#include "core/fields.hpp"

namespace talus::coupling {

struct CrusherState {
  std::int64_t n_vetoed = 0;
  std::int64_t n_mesh_failures = 0;
  std::vector<std::int64_t> vetoed_ids;                      // ascending
  std::vector<std::pair<std::int64_t, int>> unmeshable_ids;  // (id, failures), ascending by id
};

// Every field once, with its name, in the order checkpoints store them (io/binary.hpp).
template <MaybeConst<CrusherState> S, class F>
void fields(S& s, F&& f) {
  f("n_vetoed", s.n_vetoed);
  f("n_mesh_failures", s.n_mesh_failures);
  f("vetoed_ids", s.vetoed_ids);
  f("unmeshable_ids", s.unmeshable_ids);
}

}  // namespace talus::coupling
