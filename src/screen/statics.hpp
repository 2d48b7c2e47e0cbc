#pragma once
// The breakage screen's statics level: the current boundary nodal forces of a body held by two pins
// (`paper` support with three or more contacts), bounded without solving for the support reactions.
//
// Why it is sound (vectors are boundary nodal forces, 2 n_b; <a, b> = a^T D b with D the boundary
// flexibility, symmetric and positive semi-definite; hats: the current state, r: the reference).
// 1. Statics. Two pins hold four reaction components against three equations of equilibrium, so every
//    statically admissible set of reactions is one particular set plus a multiple of the tie: equal and
//    opposite forces along the line e between the pins' patch means (it is self-equilibrated: net force
//    e - e = 0, net moment (m1 - m2) x e = 0). With T^ the tie's nodal forces (+e spread over the first
//    pin's patch, -e over the second's) and f~ = loads + any admissible reactions, the solved forces are
//    f^ = f~ + tau T^ for one number tau.
// 2. Compatibility. The pinned solve (fem::BodyModel::solve_pinned_forces) holds each pin's patch mean at
//    a common rigid motion; T^ is self-equilibrated, so it does no work on a rigid motion:
//    <T^, f^> = 0, hence tau = -<T^, f~> / <T^, T^>.
// 3. Expansion about the reference. With dT = T^ - T_r and df = f~ - f_r (f_r: the reference's solved
//    forces, u_T = D T_r and u_f = D f_r stored with it), exactly
//      <T^, f~> = <T_r, f_r> + u_T . df + dT . u_f + <dT, df>,
//      <T^, T^> = <T_r, T_r> + 2 u_T . dT + <dT, dT>  >=  <T_r, T_r> + 2 u_T . dT.
//    The tie amount of f~ is chosen so that the first three terms of <T^, f~> cancel (they are linear in
//    it), leaving <dT, df>. dT and df are self-equilibrated, so by Cauchy-Schwarz and the bound Lambda of
//    fem::BodyModel::equilibrated_flexibility_bound, |<dT, df>| <= Lambda |dT| |df|, and
//      |tau| <= (Lambda |dT| |df| + rounding) / (<T_r, T_r> + 2 u_T . dT)
//    when the denominator stays above half <T_r, T_r> (else the level does not apply). The bound is
//    second order in the changes: a few steps after the reference it is tiny.
// 4. Per boundary node k, |f^_k - f_r,k| <= |f~_k - f_r,k| + tau_max |T^_k|: the screen's first bound
//    (screen.hpp, point 1) applies with these in place of the solved forces' changes.
// The level applies only where solve() itself takes the pinned route (fem::BodyModel::
// pinned_route_applies), so the analysis it stands in for is the pinned one.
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
  std::vector<double> change;      // per entry of `nodes`: the bound on |f^_k - f_r,k| of point 4, N
  std::vector<double> tie_norm;    // per entry of `nodes`: |T^_k|, N per N
};

// One statically admissible pair of reactions of two pins (point 1) at patch means m1 and m1 + len e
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
// rounding (the Lambda of point 3). Computed at each call (one 2 n_b symmetric eigenproblem, about a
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

// Points 1-4 for the current load case `lc` (two pins, pinned_route_applies) against the reference
// forces `f_ref`: per touched node the bound |f~_k - f_r,k| + tau_max |T^_k| on its force change (into
// ws.nodes and ws.change); b_max = the sum of those bounds times max_e b_ek, which bounds every element's
// stress change (Pa); and the stress scale of both states sum_k (|f^_k| + |f_r,k|) max_e b_ek (Pa, for
// the rounding margin). Returns false when the level does not apply (no reference pins, pins too close,
// the tie's energy not bounded away from 0). Only the nodes that either state touches are visited, in
// ascending order (the sums are those of a loop over every node).
bool tie_bound(const fem::BodyModel& model, const Bounds& bounds, const fem::LoadCase& lc,
               const std::vector<double>& f_ref, const PinnedReference& ref, StaticsScratch& ws,
               double& b_max, double& scale);

}  // namespace talus::screen
