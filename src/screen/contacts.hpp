#pragma once
// The breakage screen's contact level (level 1): the statics level's bound for a body held by two pins,
// computed per contact slot instead of per boundary node, before any load case is built. The pins'
// patches are placed and each load's patch weights visited once (fem::Boundary::for_each_arc_weight, the
// weights the analysis gives its patches). It applies when the contacts are as many as the reference's,
// the two weakest are its pins, every arc lies inside its slot's range and solve() would take the pinned
// route (docs/screen.md, "Level 1").
#include <span>
#include <vector>

#include "breakage/analyse.hpp"
#include "screen/statics.hpp"

namespace talus::screen {

// What the contact level reads at one node of a slot's range, copied there from the model and the
// reference's pins when the reference is made: the same values, so every sum over them is the one over
// the full boundary vectors bit for bit, but side by side, so that a check reads a few hundred bytes per
// slot rather than four vectors of the whole boundary (fewer cache lines to fetch and to prefetch).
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

// The bound of docs/screen.md ("Level 1") for the current contacts and their patch arcs: when the level
// applies, true with q the bound on sum_k |f^_k - f_r,k| top_k (Pa) and scale a bound on the stress scale of
// both states (Pa). The pins' patches are tested as solve() would take them
// (fem::BodyModel::pinned_route_applies), without a load case.
bool contact_bound(const fem::BodyModel& model, std::span<const breakage::ContactLoad> contacts,
                   std::span<const breakage::PatchArc> arcs, const PinnedReference& pins,
                   const ContactReference& ref, double& q, double& scale);

}  // namespace talus::screen
