#include "breakage/analyse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "fem/branchless.hpp"
#include "fem/stress.hpp"

namespace talus::breakage {

namespace {

// Adds the patch of contact i over its arc.
int contact_patch(const fem::BodyModel& model, std::span<const PatchArc> arcs, std::size_t i,
                  fem::LoadCase& lc) {
  return model.boundary().add_arc_patch(lc, arcs[i].s0, arcs[i].s1);
}

Vec2 contact_tangent(const fem::BodyModel& model, const ContactLoad& c) {
  const Vec2 d = c.zone_b - c.zone_a;
  if (length_squared(d) > 0.0) return normalized(d);
  return model.boundary().tangent(model.boundary().arc_position(c.point));
}

void build_equilibrium(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                       std::span<const PatchArc> arcs, fem::LoadCase& lc) {
  lc.clear();
  for (std::size_t i = 0; i < contacts.size(); ++i)
    lc.loads.push_back({contact_patch(model, arcs, i, lc), contacts[i].force});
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

// Two contacts, with either paper support: the weaker pinned, the other a roller.
void build_pin_and_contact_roller(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                                  std::span<const PatchArc> arcs, const std::vector<int>& order,
                                  fem::LoadCase& lc) {
  const ContactLoad& roller = contacts[order[1]];
  const int pp = contact_patch(model, arcs, order[0], lc);
  lc.constraints.push_back({pp, {1.0, 0.0}});
  lc.constraints.push_back({pp, {0.0, 1.0}});
  // The roller is free along the contact normal, where its normal force is applied, and held along the
  // tangent; its tangential force is replaced by the reaction.
  const Vec2 t = contact_tangent(model, roller);
  const int pr = contact_patch(model, arcs, order[1], lc);
  lc.loads.push_back({pr, roller.force - dot(roller.force, t) * t});
  lc.constraints.push_back({pr, t});
}

void build_paper(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                 std::span<const PatchArc> arcs, std::vector<int>& order, fem::LoadCase& lc) {
  lc.clear();
  const int n = static_cast<int>(contacts.size());
  // The weakest contacts are pinned: pinning the strongest would delete the body's main load path.
  stable_order_by_force(contacts, order);
  if (n == 2) {
    build_pin_and_contact_roller(model, contacts, arcs, order, lc);
    return;
  }
  for (int k = 0; k < n; ++k) {
    const int pa = contact_patch(model, arcs, order[k], lc);
    if (k < 2) {
      lc.constraints.push_back({pa, {1.0, 0.0}});
      lc.constraints.push_back({pa, {0.0, 1.0}});
    } else {
      lc.loads.push_back({pa, contacts[order[k]].force});
    }
  }
}

// The same two contacts as `paper`: the weakest pinned in both directions, the second weakest on a
// roller free along the line from the pin's patch mean to its own and held across it, so that the three
// reactions follow from statics alone (moments about the pin give the roller's, the net force the pin's).
// Pins at one place leave no line: the roller is then held along x, which leaves the rotation about the
// pin free, and the solve reports the mechanism (and falls back to equilibrium).
void build_paper_roller(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                        std::span<const PatchArc> arcs, std::vector<int>& order, fem::LoadCase& lc) {
  lc.clear();
  const int n = static_cast<int>(contacts.size());
  stable_order_by_force(contacts, order);
  if (n == 2) {
    build_pin_and_contact_roller(model, contacts, arcs, order, lc);
    return;
  }
  const int pp = contact_patch(model, arcs, order[0], lc);
  const int pr = contact_patch(model, arcs, order[1], lc);
  const Vec2 joining = lc.patches[pr].mean - lc.patches[pp].mean;
  const Vec2 across = length_squared(joining) > 0.0 ? perp(normalized(joining)) : Vec2{1.0, 0.0};
  lc.constraints.push_back({pp, {1.0, 0.0}});
  lc.constraints.push_back({pp, {0.0, 1.0}});
  lc.constraints.push_back({pr, across});
  for (int k = 2; k < n; ++k)
    lc.loads.push_back({contact_patch(model, arcs, order[k], lc), contacts[order[k]].force});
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

bool loads_to_analyse(std::span<const ContactLoad> contacts, const BreakageParams& params) {
  // Nothing to analyse when every force is zero (NaN forces go on), or with paper supports (either) and
  // fewer than two contacts to hold.
  return has_load(contacts) && (params.support == Support::kEquilibrium || contacts.size() >= 2);
}

bool build_load_case(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                     std::span<const PatchArc> arcs, const BreakageParams& params, Scratch& scratch) {
  if (!loads_to_analyse(contacts, params)) return false;
  switch (params.support) {
    case Support::kPaper:
      build_paper(model, contacts, arcs, scratch.order, scratch.load_case);
      break;
    case Support::kPaperRoller:
      build_paper_roller(model, contacts, arcs, scratch.order, scratch.load_case);
      break;
    case Support::kEquilibrium:
      build_equilibrium(model, contacts, arcs, scratch.load_case);
      break;
  }
  return true;
}

bool build_load_case(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                     const BreakageParams& params, Scratch& scratch) {
  if (!loads_to_analyse(contacts, params)) return false;
  patch_arcs(model, contacts, scratch.arcs);
  return build_load_case(model, contacts, scratch.arcs, params, scratch);
}

BreakageDecision solve_and_decide(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                                  const BreakageParams& params, Scratch& scratch) {
  fem::SolveStatus status = model.solve(scratch.load_case, scratch.ws);
  const bool fallback = params.support != Support::kEquilibrium && status != fem::SolveStatus::kOk;
  if (fallback) {  // e.g. both held contacts at the same place
    patch_arcs(model, contacts, scratch.arcs);
    build_equilibrium(model, contacts, scratch.arcs, scratch.load_case);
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
