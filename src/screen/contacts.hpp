#pragma once
// The breakage screen's contact level: the statics level's bound (statics.hpp) for a body held by
// two pins, computed per contact slot instead of per boundary node. No load case is built and no
// nodal force vector is formed: the two pins' patches are placed, and each load's patch weights are
// visited once (fem::BodyModel::for_each_arc_weight, the weights add_arc_patch gives the analysis).
//
// Why it is sound (notation of screen.hpp and statics.hpp; top_k = max_e b_ek; slot i holds the
// current contact i and the reference's contact i; G_i its force: the contact force of a load, the
// reaction of a pin; w_ik its patch weights; r: the reference).
// 1. Slots. The reference's solved forces are f_r = sum_i spread(P^r_i, G^r_i) (the solve adds the
//    loads and the pins' reactions over their patches), up to its rounding; the current solved forces
//    f^ likewise with the current pins' reactions R_p. So f^ - f_r = sum_i d_i with d_i = spread(P_i,
//    G_i) - spread(P^r_i, G^r_i), and by the triangle inequality per node
//      sum_k |f^_k - f_r,k| top_k <= sum_i sum_k |d_i,k| top_k,   |f^ - f_r| <= sum_i |d_i|.
// 2. Range. Slot i keeps the nodes under its reference patch's edges and one edge more on either side
//    (at most kSlotNodes), the arc interval [lo_i, hi_i] they span and the reference weights on them. A
//    current arc inside [lo_i, hi_i] (with room for rounding) covers only edges of the range, so its
//    weights lie on those nodes too, and d_i is computed exactly over them.
// 3. Statics. The pins' patches are placed as build_paper places them, so the tie T^ (unit force along
//    e, from the first pin's patch mean m_1 to the second's m_2) is the statics level's; the loads'
//    patch means come from their weights. With the particular reactions A_1, A_2 of statics.cpp
//    and a tie amount t, G~_1 = A_1 + t e and G~_2 = A_2 - t e make an admissible set f~(t), and the
//    solved forces are f~(t) + tau T^ (statics.hpp, points 1-2).
// 4. Compatibility, expanded about the reference (statics.hpp, point 3):
//      <T^, f~> = <T_r, f_r> + u_T . (f~ - f_r) + (T^ - T_r) . u_f + <dT, df>,
//    where u_T . f~ = sum_l F_l . U_l + sum_p G~_p . U_p with U_i = sum_k w_ik u_T,k (from the weights),
//    T^ . u_f = e . (Uf_1 - Uf_2) with Uf_p = sum_k w_pk u_f,k, and <T_r, f_r> = T_r . u_f, so the
//    linear part is a0 + t a1 with a1 = e . (U_1 - U_2) = u_T . T^ and a0 the rest less u_T . f_r; t =
//    -a0 / a1 cancels it. |dT|^2 = |T^|^2 + |T_r|^2 - 2 T^ . T_r from the pins' entries; |df| <= sum_i
//    |d_i| with the pins' G~_p (point 1); <T^, T^> >= <T_r, T_r> + 2 u_T . (T^ - T_r) = 2 a1 - <T_r,
//    T_r>. So |tau| <= tau_max = (Lambda |dT| |df| + rounding) / (2 a1 - <T_r, T_r>), as in the
//    statics level.
// 5. Bound. The pins' reactions are G~_p moved by at most tau_max along e, which their exact patches
//    spread with weight W_p = sum_k w_pk top_k; so sum_k |f^_k - f_r,k| top_k <= sum_i sum_k |d~_i,k|
//    top_k + tau_max (W_1 + W_2), d~ with G~ for the pins. That bounds every element's stress change
//    (screen.hpp, point 1): level 1 compares it with the budget slack, less the margin of point 6 on a
//    stress scale bounded per slot as well.
// The level applies when the current contacts are as many as the reference's, the two weakest are the
// reference's pins, every arc lies inside its slot's range, and solve() would take the pinned route;
// otherwise the statics level decides as before. Rounding: 1e-12 of each sum's magnitude, some thousand
// times the rounding of the few operations behind each term, as in the statics level.
#include <span>
#include <vector>

#include "breakage/analyse.hpp"
#include "screen/statics.hpp"

namespace talus::screen {

// What the contact level reads at one node of a slot's range, copied there from the model and the
// reference's pins when the reference is made: the same values, so every sum over them is the one over
// the full boundary vectors bit for bit, but side by side, so that a check reads a few hundred bytes per
// slot rather than four vectors of the whole boundary (fewer cache lines to fetch and to prefetch;
// docs/performance.md, "The slots' own node data").
struct SlotNode {
  Vec2 xy{};            // the node's position, m
  Vec2 tie_disp{};      // u_T,k = (D T_r)_k, m per N
  double top = 0.0;     // max_e b_ek, Pa/N
  double weight = 0.0;  // the reference patch's weight
};
// And what it reads there for the two pins only.
struct PinNode {
  Vec2 force_disp{};  // u_f,k = (D f_r)_k, m
  Vec2 tie{};         // T_r,k, N per N
};

// What the contact level keeps of one contact slot of a reference analysed on two pins.
struct SlotReference {
  breakage::PatchArc arc;  // the reference patch's arc, m
  double lo = 0.0;         // arc interval holding the patch's nodes and one edge more on either side, m
  double hi = 0.0;         //   (unwrapped about arc.s0)
  Vec2 force{};            // the contact force (load) or the reaction (pin), N
  int first = 0;           // those nodes: first .. first + count - 1 (modulo n_b)
  int count = 0;
  int nodes = 0;       // node c of them: ContactReference::nodes[nodes + c]
  int pin_nodes = -1;  // a pin's: ContactReference::pin_nodes[pin_nodes + c] (-1: a load)
};

// The most nodes a slot's range may hold (a patch over more edges is not screened by this level).
inline constexpr int kSlotNodes = 24;

struct ContactReference {
  bool valid = false;
  int pin1 = -1, pin2 = -1;     // the slots of the two pins
  double tie_norm2 = 0.0;       // |T_r|^2
  double force_tie = 0.0;       // u_T . f_r, m (<T_r, f_r>, 0 up to the solve's rounding)
  double force_tie_size = 0.0;  // sum_k |u_T,k . f_r,k|, m: its rounding scale
  double slot_scale = 0.0;      // sum_i |G^r_i| max top_k over slot i's range, Pa
  double force_sum = 0.0;       // sum_i |G^r_i|, N
  std::vector<SlotReference> slots;
  std::vector<SlotNode> nodes;     // per slot, its range's nodes
  std::vector<PinNode> pin_nodes;  // per pin, its range's nodes
};

// Records the slots of a reference that remember_pins() accepted: `contacts` as analysed with their patch
// arcs `arcs`, the load case build_load_case made of them (scratch.load_case, scratch.order, and
// scratch.ws.reactions from the solve). Not valid unless the support was `paper` on three or more
// contacts.
void remember_contacts(const fem::BodyModel& model, const Bounds& bounds,
                       std::span<const breakage::ContactLoad> contacts,
                       std::span<const breakage::PatchArc> arcs, const breakage::Scratch& scratch,
                       const std::vector<double>& gb, const PinnedReference& pins, ContactReference& ref);

// Points 1-5 for the current contacts and their patch arcs: when the level applies, true with q the bound
// on sum_k |f^_k - f_r,k| top_k (Pa) and scale a bound on the stress scale of both states (Pa). The pins'
// patches are tested as solve() would take them (fem::BodyModel::pinned_route_applies), without a load
// case.
bool contact_bound(const fem::BodyModel& model, std::span<const breakage::ContactLoad> contacts,
                   std::span<const breakage::PatchArc> arcs, const PinnedReference& pins,
                   const ContactReference& ref, double& q, double& scale);

}  // namespace talus::screen
