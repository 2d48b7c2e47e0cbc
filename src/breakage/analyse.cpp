#include "breakage/analyse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "fem/branchless.hpp"
#include "fem/stress.hpp"

namespace talus::breakage {
namespace {

// Whether the hint proves the arc choice for middles at arc positions m_ab, m_ba and centroid c
// (PatchHint). Allowance: 1e-12 of the coordinate scale per rounded distance or boundary point, each some
// hundred times its rounding; the moves' sums get 1e-12 relative for theirs.
bool choice_holds(const fem::BodyModel& model, const PatchHint& h, double m_ab, double m_ba, Vec2 c) {
  const double e = 1e-12 * (model.coordinate_scale() + std::abs(c.x) + std::abs(c.y) + std::abs(h.point.x) +
                            std::abs(h.point.y));
  const double moved_c = std::abs(c.x - h.point.x) + std::abs(c.y - h.point.y);
  const double moves =
      (std::abs(m_ab - h.mid_ab) + std::abs(m_ba - h.mid_ba) + 2.0 * moved_c) * (1.0 + 1e-12);
  return std::abs(h.gap) > moves + 16.0 * e;
}

}  // namespace

PatchArc patch_arc(const fem::BodyModel& model, const ContactLoad& c, PatchHint* h) {
  const double p = model.perimeter();
  if (length_squared(c.zone_b - c.zone_a) <= 1e-24 * p * p) {
    const double s = h ? model.arc_position(c.point, h->a) : model.arc_position(c.point);
    return {s, s};
  }
  const double sa = h ? model.arc_position(c.zone_a, h->a) : model.arc_position(c.zone_a);
  const double sb = h ? model.arc_position(c.zone_b, h->b) : model.arc_position(c.zone_b);
  double forward = fem::fmod_positive(sb - sa + p, p);  // arc from a to b, counter-clockwise
  const double m_ab = sa + 0.5 * forward, m_ba = sb + 0.5 * (p - forward);
  bool ab;
  if (h && choice_holds(model, *h, m_ab, m_ba, c.point)) {
    ab = h->gap > 0.0;
  } else {
    const double d_ab = length_squared(model.boundary_point(m_ab) - c.point);
    const double d_ba = length_squared(model.boundary_point(m_ba) - c.point);
    ab = d_ab <= d_ba;
    if (h) *h = {h->a, h->b, c.point, m_ab, m_ba, std::sqrt(d_ba) - std::sqrt(d_ab)};
  }
  // Either arc is as likely: the chosen ends picked without a branch.
  return {fem::pick(ab, sa, sb), fem::pick(ab, sa + forward, sb + (p - forward))};
}

namespace {

// Adds the patch of a contact (patch_arc).
int contact_patch(const fem::BodyModel& model, const ContactLoad& c, fem::LoadCase& lc, PatchHint* h) {
  const PatchArc arc = patch_arc(model, c, h);
  return model.add_arc_patch(lc, arc.s0, arc.s1);
}

Vec2 contact_tangent(const fem::BodyModel& model, const ContactLoad& c) {
  const Vec2 d = c.zone_b - c.zone_a;
  if (length_squared(d) > 0.0) return normalized(d);
  return model.boundary_tangent(model.arc_position(c.point));
}

// Contact i's hint, or none.
PatchHint* hint_of(std::span<PatchHint> hints, std::size_t i) {
  return hints.empty() ? nullptr : &hints[i];
}

void build_equilibrium(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                       std::span<PatchHint> hints, fem::LoadCase& lc) {
  lc.clear();
  for (std::size_t i = 0; i < contacts.size(); ++i)
    lc.loads.push_back({contact_patch(model, contacts[i], lc, hint_of(hints, i)), contacts[i].force});
  lc.inertia = true;
}

}  // namespace

// Contact i's place is #{j : key_j < key_i} + #{j < i : key_j == key_i}, counted without branches, as
// which contact is the weaker changes from check to check; with NaN keys (no such permutation) or many
// contacts, an insertion sort (std::stable_sort would allocate its buffer at every check).
void stable_order_by_force(std::span<const ContactLoad> contacts, std::vector<int>& order) {
  constexpr int kRanked = 16;
  const int n = static_cast<int>(contacts.size());
  order.resize(n);
  double key[kRanked];
  bool finite = n <= kRanked;
  for (int i = 0; i < n && finite; ++i) {
    key[i] = length_squared(contacts[i].force);
    finite = !std::isnan(key[i]);
  }
  if (finite) {
    for (int i = 0; i < n; ++i) {
      int place = 0;
      for (int j = 0; j < n; ++j) place += (key[j] < key[i]) | ((key[j] == key[i]) & (j < i));
      order[place] = i;
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    const double k = length_squared(contacts[i].force);
    int j = i;
    for (; j > 0 && k < length_squared(contacts[order[j - 1]].force); --j) order[j] = order[j - 1];
    order[j] = i;
  }
}

namespace {

void build_paper(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                 std::span<PatchHint> hints, std::vector<int>& order, fem::LoadCase& lc) {
  lc.clear();
  const int n = static_cast<int>(contacts.size());
  // The weakest contacts are pinned: pinning the strongest would delete the body's main load path.
  stable_order_by_force(contacts, order);
  if (n == 2) {
    const ContactLoad& pin = contacts[order[0]];
    const ContactLoad& roller = contacts[order[1]];
    const int pp = contact_patch(model, pin, lc, hint_of(hints, order[0]));
    lc.constraints.push_back({pp, {1.0, 0.0}});
    lc.constraints.push_back({pp, {0.0, 1.0}});
    // The roller is free along the contact normal, where its normal force is applied, and held along the
    // tangent; its tangential force is replaced by the reaction.
    const Vec2 t = contact_tangent(model, roller);
    const int pr = contact_patch(model, roller, lc, hint_of(hints, order[1]));
    lc.loads.push_back({pr, roller.force - dot(roller.force, t) * t});
    lc.constraints.push_back({pr, t});
    return;
  }
  for (int k = 0; k < n; ++k) {
    const ContactLoad& c = contacts[order[k]];
    const int pa = contact_patch(model, c, lc, hint_of(hints, order[k]));
    if (k < 2) {
      lc.constraints.push_back({pa, {1.0, 0.0}});
      lc.constraints.push_back({pa, {0.0, 1.0}});
    } else {
      lc.loads.push_back({pa, c.force});
    }
  }
}

}  // namespace

bool crosses(const fem::BodyModel& model, int element, const Line& line) {
  const auto& tri = model.mesh().elements[element];
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  for (int i : tri) {
    const double d = cross(line.direction, model.mesh().nodes[i] - line.point);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return lo < 0.0 && hi > 0.0;
}

bool has_load(std::span<const ContactLoad> contacts) {
  bool loaded = false;
  for (const ContactLoad& c : contacts) loaded = loaded || !(c.force.x == 0.0 && c.force.y == 0.0);
  return loaded;
}

bool build_load_case(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                     const BreakageParams& params, Scratch& scratch, std::span<PatchHint> hints) {
  // Nothing to analyse when every force is zero (a sum of force magnitudes that is 0; NaN forces go on).
  if (!has_load(contacts)) return false;
  if (params.support == Support::kPaper) {
    if (contacts.size() < 2) return false;
    build_paper(model, contacts, hints, scratch.order, scratch.load_case);
  } else {
    build_equilibrium(model, contacts, hints, scratch.load_case);
  }
  return true;
}

BreakageDecision solve_and_decide(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                                  const BreakageParams& params, Scratch& scratch) {
  fem::SolveStatus status = model.solve(scratch.load_case, scratch.ws);
  const bool fallback = params.support == Support::kPaper && status != fem::SolveStatus::kOk;
  if (fallback) {  // e.g. both pinned contacts at the same place
    build_equilibrium(model, contacts, {}, scratch.load_case);
    status = model.solve(scratch.load_case, scratch.ws);
  }
  if (status != fem::SolveStatus::kOk) {
    BreakageDecision none;
    none.n_elements = model.n_elements();
    return none;
  }
  BreakageDecision d = decide(model, params, scratch);
  d.support_fallback = fallback;
  return d;
}

BreakageDecision analyse(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                         const BreakageParams& params, Scratch& scratch) {
  if (!build_load_case(model, contacts, params, scratch)) {
    BreakageDecision none;
    none.n_elements = model.n_elements();
    return none;
  }
  return solve_and_decide(model, contacts, params, scratch);
}

}  // namespace talus::breakage
