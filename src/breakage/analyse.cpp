#include "breakage/analyse.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fem/stress.hpp"

namespace talus::breakage {
namespace {

// Adds the patch of a contact: the part of the body's boundary between the two crossing points that lies
// in the overlap (of the two arcs between them, the one whose middle is nearer the overlap centroid).
int contact_patch(const fem::BodyModel& model, const ContactLoad& c, fem::LoadCase& lc) {
  const double p = model.perimeter();
  if (length_squared(c.zone_b - c.zone_a) <= 1e-24 * p * p) {
    const double s = model.arc_position(c.point);
    return model.add_arc_patch(lc, s, s);
  }
  const double sa = model.arc_position(c.zone_a);
  const double sb = model.arc_position(c.zone_b);
  double forward = std::fmod(sb - sa + p, p);  // arc from a to b, counter-clockwise
  const Vec2 mid_ab = model.boundary_point(sa + 0.5 * forward);
  const Vec2 mid_ba = model.boundary_point(sb + 0.5 * (p - forward));
  if (length_squared(mid_ab - c.point) <= length_squared(mid_ba - c.point))
    return model.add_arc_patch(lc, sa, sa + forward);
  return model.add_arc_patch(lc, sb, sb + (p - forward));
}

Vec2 contact_tangent(const fem::BodyModel& model, const ContactLoad& c) {
  const Vec2 d = c.zone_b - c.zone_a;
  if (length_squared(d) > 0.0) return normalized(d);
  return model.boundary_tangent(model.arc_position(c.point));
}

void build_equilibrium(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                       fem::LoadCase& lc) {
  lc.clear();
  for (const ContactLoad& c : contacts) lc.loads.push_back({contact_patch(model, c, lc), c.force});
  lc.inertia = true;
}

void build_paper(const fem::BodyModel& model, std::span<const ContactLoad> contacts, std::vector<int>& order,
                 fem::LoadCase& lc) {
  lc.clear();
  const int n = static_cast<int>(contacts.size());
  order.resize(n);
  std::iota(order.begin(), order.end(), 0);
  // The weakest contacts are pinned: pinning the strongest would delete the body's main load path.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return length_squared(contacts[a].force) < length_squared(contacts[b].force);
  });
  if (n == 2) {
    const ContactLoad& pin = contacts[order[0]];
    const ContactLoad& roller = contacts[order[1]];
    const int pp = contact_patch(model, pin, lc);
    lc.constraints.push_back({pp, {1.0, 0.0}});
    lc.constraints.push_back({pp, {0.0, 1.0}});
    // The roller is free along the contact normal, where its normal force is applied, and held along the
    // tangent; its tangential force is replaced by the reaction.
    const Vec2 t = contact_tangent(model, roller);
    const int pr = contact_patch(model, roller, lc);
    lc.loads.push_back({pr, roller.force - dot(roller.force, t) * t});
    lc.constraints.push_back({pr, t});
    return;
  }
  for (int k = 0; k < n; ++k) {
    const ContactLoad& c = contacts[order[k]];
    const int pa = contact_patch(model, c, lc);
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
  double lo = INFINITY, hi = -INFINITY;
  for (int i : tri) {
    const double d = cross(line.direction, model.mesh().nodes[i] - line.point);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return lo < 0.0 && hi > 0.0;
}

BreakageDecision analyse(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                         const BreakageParams& params, Scratch& scratch) {
  BreakageDecision none;
  none.n_elements = model.n_elements();
  double total = 0.0;
  for (const ContactLoad& c : contacts) total += length(c.force);
  if (contacts.empty() || total == 0.0) return none;
  fem::SolveStatus status = fem::SolveStatus::kOk;
  bool fallback = false;
  if (params.support == Support::kPaper) {
    if (contacts.size() < 2) return none;
    build_paper(model, contacts, scratch.order, scratch.load_case);
    status = model.solve(scratch.load_case, scratch.ws);
    fallback = status != fem::SolveStatus::kOk;  // e.g. both pinned contacts at the same place
  }
  if (params.support == Support::kEquilibrium || fallback) {
    build_equilibrium(model, contacts, scratch.load_case);
    status = model.solve(scratch.load_case, scratch.ws);
  }
  if (status != fem::SolveStatus::kOk) return none;
  BreakageDecision d = decide(model, params, scratch);
  d.support_fallback = fallback;
  return d;
}

}  // namespace talus::breakage
