#pragma once
// One load set on a body's FE model: loads and supports on boundary patches, plus whether the body's
// inertia balances what is left.
#include <vector>

#include "core/vec2.hpp"

namespace talus::fem {

// A unit force spread over boundary nodes: weights sum to 1. As a load it carries force F as w_i F at
// boundary node i; as a support it holds the weighted mean displacement sum w_i u_i (a distributing
// coupling, work-conjugate to the load).
struct PatchEntry {
  int bnode;      // index into the boundary loop
  double weight;  // dimensionless
};
struct Patch {
  int begin = 0;  // range in LoadCase::entries
  int end = 0;
  Vec2 mean;  // sum w_i x_i, m: the point through which the patch's resultant acts
};

struct LoadCase {
  struct Load {
    int patch;
    Vec2 force;  // N
  };
  struct Constraint {
    int patch;
    Vec2 direction;  // unit vector: the patch's mean displacement along it is held at zero
  };
  std::vector<PatchEntry> entries;
  std::vector<Patch> patches;
  std::vector<Load> loads;
  std::vector<Constraint> constraints;
  // Equilibrium support: the net force and moment of the loads are balanced by the d'Alembert body force
  // -rho t (a + alpha x r) of the rigid body (independent of rho). Constraints are then normally empty.
  bool inertia = false;

  void clear() {
    entries.clear();
    patches.clear();
    loads.clear();
    constraints.clear();
    inertia = false;
  }
};

// Adds the consistent nodal forces of a resultant f (N) on patch `patch` to a boundary force vector g
// (2 n_b, N): each entry's weight times f at its node.
inline void spread(const LoadCase& lc, int patch, Vec2 f, std::vector<double>& g) {
  const Patch& pa = lc.patches[patch];
  for (int i = pa.begin; i < pa.end; ++i) {
    g[2 * lc.entries[i].bnode] += lc.entries[i].weight * f.x;
    g[2 * lc.entries[i].bnode + 1] += lc.entries[i].weight * f.y;
  }
}

}  // namespace talus::fem
