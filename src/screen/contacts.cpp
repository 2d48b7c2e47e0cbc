// The breakage screen's contact level (the proof is in contacts.hpp).
#include "screen/contacts.hpp"

#include <algorithm>
#include <cmath>

namespace talus::screen {
namespace {

using breakage::ContactLoad;
using breakage::PatchArc;

// Relative room for the rounding of a sum of a few dozen products (docs/screen.md, "Level 1").
constexpr double kRound = 1e-12;

// |v| as sqrt(x^2 + y^2), a few times cheaper than std::hypot (length()): within two ulps of it while
// the squares neither overflow nor underflow, which forces between 1e-150 and 1e150 N do not; a smaller
// change is far inside the strength margin of the slacks (docs/screen.md, point 6).
double norm(Vec2 v) {
  return std::sqrt(length_squared(v));
}

double edge_length(std::span<const double> arc, int nb, int k) {
  k = (k % nb + nb) % nb;
  return arc[k + 1] - arc[k];
}

// Point 2: the arc interval [lo, hi] of the edges under `a` and one more on either side (unwrapped about
// a.s0), and its nodes first .. first + count - 1 (modulo n_b). False when it reaches half the boundary.
bool slot_range(const fem::BodyModel& model, PatchArc a, double& lo, double& hi, int& first, int& count) {
  const auto arc = model.boundary().arc_lengths();
  const int nb = model.n_boundary();
  const double p = model.boundary().perimeter();
  const int k0 = model.boundary().edge_at(a.s0), k1 = model.boundary().edge_at(a.s1);
  lo = a.s0 - (fem::fmod_positive(a.s0, p) - arc[k0]) - edge_length(arc, nb, k0 - 1);
  hi = a.s1 + (arc[k1 + 1] - fem::fmod_positive(a.s1, p)) + edge_length(arc, nb, k1 + 1);
  first = (k0 - 1 + nb) % nb;
  count = (k1 - k0 + nb) % nb + 4;
  return nb >= 4 && hi - lo < 0.5 * p && count <= nb;
}

// What the pins' exact patches give (docs/screen.md, "Level 1", points 4 and 5), from their weights over
// their slots' ranges: per pin sum_k w_k u_T,k, sum_k w_k u_f,k and sum_k w_k top_k, and of the tie T^ =
// spread(P_1, e) - spread(P_2, e): T^ . T_r and sum_p sum_k w_pk^2, which is |T^|^2 when the pins share no
// node and more when they do (the weights are >= 0), so a bound on |dT| either way.
struct PinSums {
  Vec2 u[2], uf[2];
  double w_top[2] = {0.0, 0.0};
  double tie_ref = 0.0, tie2 = 0.0;
  double cur[2][kSlotNodes] = {};  // the weights over the range
};
void pin_sums(Vec2 e, const ContactReference& ref, const SlotReference* slot[2], PinSums& s) {
  for (int p = 0; p < 2; ++p) {
    const double* cur = s.cur[p];
    const Vec2 dir = p == 0 ? e : -e;
    const SlotNode* node = &ref.nodes[static_cast<std::size_t>(slot[p]->nodes)];
    const PinNode* pin = &ref.pin_nodes[static_cast<std::size_t>(slot[p]->pin_nodes)];
    for (int c = 0; c < slot[p]->count; ++c) {
      s.u[p] += cur[c] * node[c].tie_disp;
      s.uf[p] += cur[c] * pin[c].force_disp;
      s.w_top[p] += cur[c] * node[c].top;
      s.tie_ref += cur[c] * dot(dir, pin[c].tie);
      s.tie2 += cur[c] * cur[c];
    }
  }
}

// Whether contacts pin1 and pin2 come first in stable_order_by_force's order, in that order (a NaN force:
// no).
bool weakest_two_are(std::span<const ContactLoad> contacts, int pin1, int pin2) {
  const double k1 = length_squared(contacts[pin1].force), k2 = length_squared(contacts[pin2].force);
  bool ok = k1 < k2 || (k1 == k2 && pin1 < pin2);
  for (int j = 0; j < static_cast<int>(contacts.size()); ++j) {
    if (j == pin1 || j == pin2) continue;
    const double kj = length_squared(contacts[j].force);
    ok = ok && (k2 < kj || (k2 == kj && pin2 < j));
  }
  return ok;
}

// One slot's change, spread(P, g) - spread(P^r, g_r), over its range (`cur`: the current patch's weights
// over the same nodes): sum_k |.|_k top_k (point 5 of level 1) and its Euclidean norm (for |df|, point 4).
struct SlotChange {
  double top_weighted = 0.0;  // Pa
  double norm = 0.0;          // N
};
SlotChange slot_change(const ContactReference& ref, const SlotReference& s, const double* cur, Vec2 g) {
  SlotChange out;
  double norm2 = 0.0;
  const SlotNode* node = &ref.nodes[static_cast<std::size_t>(s.nodes)];
  for (int c = 0; c < s.count; ++c) {
    const Vec2 d = cur[c] * g - node[c].weight * s.force;
    const double d2 = length_squared(d);
    out.top_weighted += std::sqrt(d2) * node[c].top;
    norm2 += d2;
  }
  out.norm = std::sqrt(norm2);
  return out;
}

// Point 2: every contact's arc inside its slot's range (unwrapped about the reference arc's start, with
// room for rounding).
bool arcs_inside(const fem::BodyModel& model, std::span<const PatchArc> arcs, const ContactReference& ref) {
  const double p = model.boundary().perimeter();
  const double inside = 1e-12 * p;
  for (std::size_t i = 0; i < arcs.size(); ++i) {
    const PatchArc a = arcs[i];
    const SlotReference& s = ref.slots[i];
    const double d = s.arc.s0 - a.s0;
    const double shift = d > 0.5 * p ? p : d < -0.5 * p ? -p : 0.0;
    if (!(a.s0 + shift >= s.lo + inside && a.s1 + shift <= s.hi - inside)) return false;
  }
  return true;
}

// The weights of arc `a` (those add_arc_patch gives) added to cur[] over the slot's range, each also
// given to visit(node, w) with the node's SlotNode. False if one falls outside the range: cannot happen
// for an arc inside it (arcs_inside), but never trusted (its weight then goes to the range's first node,
// and the sums are discarded).
template <class Visit>
bool range_weights(const fem::BodyModel& model, PatchArc a, const ContactReference& ref,
                   const SlotReference& s, double* cur, Visit&& visit) {
  const int nb = model.n_boundary();
  const SlotNode* node = &ref.nodes[static_cast<std::size_t>(s.nodes)];
  bool inside = true;
  model.boundary().for_each_arc_weight(a.s0, a.s1, [&](int k, double w) {
    int c = k - s.first;
    if (c < 0) c += nb;
    inside = inside && c < s.count;
    c = c < s.count ? c : 0;
    visit(node[c], w);
    cur[c] += w;
  });
  return inside;
}

// The loads' sums (level 1, points 3-5): their total force and moment about the origin from their patch
// means, sum_l F_l . U_l (and its magnitude), the bound's terms sum_l sum_k |d_l,k| top_k, sum_l |d_l|, and
// their stress scale sum_l |F_l| W_l.
struct LoadSums {
  Vec2 total{};
  double moment = 0.0, lin = 0.0, lin_size = 0.0;
  double q = 0.0, df = 0.0, scale = 0.0;
};
bool load_sums(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
               std::span<const PatchArc> arcs, const ContactReference& ref, LoadSums& out) {
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (static_cast<int>(i) == ref.pin1 || static_cast<int>(i) == ref.pin2) continue;
    const SlotReference& s = ref.slots[i];
    Vec2 mean{}, u{};
    double w_top = 0.0, cur[kSlotNodes] = {};
    const auto sums = [&](const SlotNode& node, double w) {
      mean += w * node.xy;
      u += w * node.tie_disp;
      w_top += w * node.top;
    };
    if (!range_weights(model, arcs[i], ref, s, cur, sums)) return false;
    const Vec2 f = contacts[i].force;
    out.total += f;
    out.moment += cross(mean, f);
    out.lin += dot(f, u);
    out.lin_size += std::abs(dot(f, u));
    const SlotChange sc = slot_change(ref, s, cur, f);
    out.q += sc.top_weighted;
    out.df += sc.norm;
    out.scale += norm(f) * w_top;
  }
  return true;
}

}  // namespace

void remember_contacts(const fem::BodyModel& model, const Bounds& bounds,
                       std::span<const ContactLoad> contacts, std::span<const PatchArc> arcs,
                       const breakage::Scratch& scratch, const std::vector<double>& gb,
                       const PinnedReference& pins, ContactReference& ref) {
  ref.valid = false;
  const fem::LoadCase& lc = scratch.load_case;
  const std::size_t n = contacts.size();
  if (!pins.valid || n < 3 || arcs.size() != n || lc.patches.size() != n || lc.loads.size() != n - 2 ||
      scratch.order.size() != n || scratch.ws.reactions.size() != 4)
    return;
  const auto top = bounds.node_bounds();
  const auto xy = model.boundary().nodes();
  const std::vector<double>& ut = pins.tie_disp;
  const int nb = model.n_boundary();
  ref.slots.resize(n);
  ref.nodes.clear();
  ref.pin_nodes.clear();
  ref.pin1 = scratch.order[0];
  ref.pin2 = scratch.order[1];
  ref.slot_scale = ref.force_sum = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    // build_paper placed contact order[j]'s patch j: the pins first, then the loads.
    const int i = scratch.order[j];
    SlotReference& s = ref.slots[i];
    s.arc = arcs[i];
    int first = 0, count = 0;
    if (!slot_range(model, s.arc, s.lo, s.hi, first, count) || count > kSlotNodes) return;
    s.first = first;
    s.count = count;
    s.nodes = static_cast<int>(ref.nodes.size());
    s.pin_nodes = j < 2 ? static_cast<int>(ref.pin_nodes.size()) : -1;
    double top_max = 0.0;  // over the range: the reference's stress scale through this slot
    for (int c = 0; c < count; ++c) {
      const std::size_t k = static_cast<std::size_t>((first + c) % nb);
      ref.nodes.push_back({xy[k], {ut[2 * k], ut[2 * k + 1]}, top[k], 0.0});
      if (j < 2)
        ref.pin_nodes.push_back(
            {{pins.force_disp[2 * k], pins.force_disp[2 * k + 1]}, {pins.tie[2 * k], pins.tie[2 * k + 1]}});
      top_max = std::max(top_max, top[k]);
    }
    const fem::Patch& pa = lc.patches[j];
    for (int k = pa.begin; k < pa.end; ++k) {
      const int c = (lc.entries[k].bnode - first + nb) % nb;
      if (c >= count) return;  // not in its range: cannot happen (slot_range), but never trusted
      ref.nodes[static_cast<std::size_t>(s.nodes + c)].weight += lc.entries[k].weight;
    }
    const std::vector<double>& r = scratch.ws.reactions;  // pin j: constraints 2 j (x) and 2 j + 1 (y)
    s.force = j < 2 ? Vec2{r[2 * j], r[2 * j + 1]} : contacts[i].force;
    ref.slot_scale += length(s.force) * top_max;
    ref.force_sum += length(s.force);
  }
  ref.tie_norm2 = ref.force_tie = ref.force_tie_size = 0.0;
  for (std::size_t k = 0; k < gb.size(); ++k) {
    ref.tie_norm2 += pins.tie[k] * pins.tie[k];
    ref.force_tie += ut[k] * gb[k];
    ref.force_tie_size += std::abs(ut[k] * gb[k]);
  }
  ref.valid = std::isfinite(ref.slot_scale) && std::isfinite(ref.force_tie);
}

bool contact_bound(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                   std::span<const PatchArc> arcs, const PinnedReference& pins, const ContactReference& ref,
                   double& q, double& scale) {
  const std::size_t n = contacts.size();
  if (!ref.valid || !pins.valid || n != ref.slots.size() || arcs.size() != n) return false;
  if (!weakest_two_are(contacts, ref.pin1, ref.pin2)) return false;
  if (!arcs_inside(model, arcs, ref)) return false;
  // Point 3: the pins' patches as build_paper places them, held as solve() would hold them.
  const SlotReference* pin_slot[2] = {&ref.slots[ref.pin1], &ref.slots[ref.pin2]};
  PinSums ps;
  Vec2 m[2];
  for (int k = 0; k < 2; ++k) {
    // The means summed in add_arc_patch's order: the same bits.
    const auto mean = [&](const SlotNode& node, double w) { m[k] += w * node.xy; };
    const PatchArc& a = arcs[k == 0 ? ref.pin1 : ref.pin2];
    if (!range_weights(model, a, ref, *pin_slot[k], ps.cur[k], mean)) return false;
  }
  const Vec2 held[4] = {{1.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}, {0.0, 1.0}}, at[4] = {m[0], m[0], m[1], m[1]};
  if (!model.pinned_route_applies(held, at)) return false;
  const double len = length(m[1] - m[0]);
  if (!(len > 1e-9 * model.sqrt_area())) return false;
  const Vec2 e = (m[1] - m[0]) / len;
  pin_sums(e, ref, pin_slot, ps);
  LoadSums ls;
  if (!load_sums(model, contacts, arcs, ref, ls)) return false;
  // Particular reactions, as the statics level forms them.
  const PinReactions particular = particular_reactions(m[0], e, len, ls.total, ls.moment);
  const Vec2 a1v = particular.first, a2v = particular.second;
  // Point 4: the tie amount that cancels the linear part, and what is left of it.
  const double a0 =
      ls.lin + dot(a1v, ps.u[0]) + dot(a2v, ps.u[1]) + dot(e, ps.uf[0] - ps.uf[1]) - ref.force_tie;
  const double a1 = dot(e, ps.u[0] - ps.u[1]);
  const double energy_low = 2.0 * a1 - pins.tie_energy - 1e-9 * (std::abs(a1) + pins.tie_energy);
  if (!(a1 > 0.0) || !(energy_low >= 0.5 * pins.tie_energy)) return false;
  const double t = -a0 / a1;
  const Vec2 g[2] = {a1v + t * e, a2v - t * e};
  const double dt2 = ps.tie2 + ref.tie_norm2 - 2.0 * ps.tie_ref + kRound * (ps.tie2 + ref.tie_norm2);
  double q_pins = 0.0, df = ls.df + kRound * ref.force_sum;  // the reference's slot sum: rounding
  for (int k = 0; k < 2; ++k) {
    const SlotChange sc = slot_change(ref, *pin_slot[k], ps.cur[k], g[k]);
    q_pins += sc.top_weighted;
    df += sc.norm;
  }
  const double size = ls.lin_size + std::abs(dot(a1v, ps.u[0])) + std::abs(dot(a2v, ps.u[1])) +
                      std::abs(dot(e, ps.uf[0])) + std::abs(dot(e, ps.uf[1])) + std::abs(t * a1) +
                      std::abs(ref.force_tie) + ref.force_tie_size;
  const double work =
      std::abs(a0 + t * a1) + pins.flex_bound * std::sqrt(std::max(dt2, 0.0)) * df + kRound * size;
  const double tau_max = work / energy_low * (1.0 + 1e-9);
  // Point 5.
  q = (ls.q + q_pins + tau_max * (ps.w_top[0] + ps.w_top[1]) + kRound * ref.slot_scale) * (1.0 + 1e-9);
  scale = ls.scale + ref.slot_scale;
  for (int k = 0; k < 2; ++k) scale += (norm(g[k]) + tau_max) * ps.w_top[k];
  return std::isfinite(q) && std::isfinite(scale);
}

}  // namespace talus::screen
