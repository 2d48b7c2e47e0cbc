#pragma once
// The breakage screen's statics level (levels 2 and 3): the current boundary nodal forces of a body held
// by two pins (`paper` support with three or more contacts) bounded without solving for the support
// reactions, from the statics of the tie between the pins and an expansion about the reference's pinned
// solve (docs/screen.md, "Level 2"). It applies only where solve() itself takes the pinned route
// (fem::BodyModel::pinned_route_applies), so the analysis it stands in for is the pinned one.
#include <cstdint>
#include <vector>

#include "core/vec2.hpp"
#include "fem/body_model.hpp"
#include "screen/bounds.hpp"

namespace talus::screen {

// What the statics level keeps of a reference analysed with two pins.
struct PinnedReference {
  bool valid = false;
  std::vector<double> tie;         // T_r, N per N of tie force
  std::vector<double> tie_disp;    // D T_r, m per N
  std::vector<double> force_disp;  // D f_r, m
  double tie_work = 0.0;           // T_r . D f_r, m (0 up to the rounding of the solve)
  double tie_energy = 0.0;         // T_r . D T_r, m/N
  double flex_bound = 0.0;         // equilibrated_flexibility_bound() of the body, m/N (0: not yet asked)
  std::vector<int> nodes;          // the boundary nodes where f_r or T_r is not zero, ascending
};

// The statics level's work space (one per thread, in screen::Scratch).
struct StaticsScratch {
  std::vector<double> f, tie;      // f~ and T^, 2 n_b
  std::vector<std::uint8_t> mark;  // n_b, all 0 between calls
  std::vector<int> nodes;          // the nodes either state touches, ascending
  std::vector<double> change;      // per entry of `nodes`: the bound on |f^_k - f_r,k| (level 2, point 4), N
  std::vector<double> tie_norm;    // per entry of `nodes`: |T^_k|, N per N
};

// One statically admissible pair of reactions of two pins at patch means m1 and m1 + len e
// (e a unit vector) against loads of net force `total` and net moment `moment` about the origin (N m):
// moments about the first pin give the second's component across the pin line, the net force the
// first's; along the line each takes half.
struct PinReactions {
  Vec2 first, second;  // N
};
inline PinReactions particular_reactions(Vec2 m1, Vec2 e, double len, Vec2 total, double moment) {
  const Vec2 n = perp(e);
  // m1 x r1 + m2 x r2 = m1 x (r1 + r2) + len (e x r2) = -m1 x total + len (r2 . n) = -moment.
  const double r2n = (cross(m1, total) - moment) / len;
  const double r1n = -dot(total, n) - r2n;
  const double along = -0.5 * dot(total, e);
  return {along * e + r1n * n, along * e + r2n * n};
}

// An upper bound on a^T D a / |a|^2 over the self-equilibrated boundary nodal force vectors a (D the
// boundary flexibility, m/N): the largest eigenvalue of D on that subspace, plus a margin for its
// rounding (the Lambda of level 2, point 3). Computed at each call (one 2 n_b symmetric eigenproblem, about a
// tenth of the cost of building the model): remember_pins asks once per body. 0 without influence data.
double equilibrated_flexibility_bound(const fem::BodyModel& model);
// u = D f, m, for a boundary nodal force vector f (2 n_b, N), from the columns of D at f's non-zero DOFs.
void boundary_displacements(const fem::BodyModel& model, const std::vector<double>& f,
                            std::vector<double>& u);

// Whether the load case holds the body by two pins: four constraints, x and y on one patch, then x and y
// on another (as build_load_case makes them), no inertia.
bool two_pins(const fem::LoadCase& lc);

// Records the reference: `lc` (two pins) and its solved boundary forces `gb`; the body's flexibility
// bound is computed at its first pinned reference and kept.
void remember_pins(const fem::BodyModel& model, const fem::LoadCase& lc, const std::vector<double>& gb,
                   PinnedReference& ref);

// The bound of docs/screen.md ("Level 2") for the current load case `lc` (two pins, pinned_route_applies)
// against the reference forces `f_ref`: per touched node the bound |f~_k - f_r,k| + tau_max |T^_k| on its
// force change (into ws.nodes and ws.change); b_max = the sum of those bounds times max_e b_ek, which bounds
// every element's stress change (Pa); and the stress scale of both states sum_k (|f^_k| + |f_r,k|) max_e b_ek
// (Pa, for the rounding margin). Returns false when the level does not apply (no reference pins, pins too
// close, the tie's energy not bounded away from 0). Only the nodes that either state touches are visited, in
// ascending order (the sums are those of a loop over every node).
bool tie_bound(const fem::BodyModel& model, const Bounds& bounds, const fem::LoadCase& lc,
               const std::vector<double>& f_ref, const PinnedReference& ref, StaticsScratch& ws,
               double& b_max, double& scale);

}  // namespace talus::screen
