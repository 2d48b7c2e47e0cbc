// The breakage screen (the proof is in docs/screen.md).
#include "screen/screen.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/prefetch.hpp"
#include "core/simd.hpp"

namespace talus::screen {
namespace {

using breakage::BreakageDecision;
using breakage::BreakageParams;
using breakage::ContactLoad;
using breakage::Criterion;
using breakage::HoekBrown;

// The boundary data that placing contact patches reads: the corners and arc lengths, which finding arc
// positions and arc weights needs, and with the nodes' positions what the patches' means need (memory
// hints, no effect on any result).
void prefetch_arcs(const fem::Boundary& b) {
  prefetch_range(b.corners().data(), b.corners().size_bytes());
  prefetch_range(b.arc_lengths().data(), b.arc_lengths().size_bytes());
}
void prefetch_boundary(const fem::Boundary& b) {
  prefetch_arcs(b);
  prefetch_range(b.nodes().data(), b.nodes().size_bytes());
}

// Rounding margins (docs/screen.md, point 6): relative to the stress scale of the loads, and to sigma_c.
constexpr double kRelativeMargin = 1e-4;
constexpr double kStrengthMargin = 1e-6;

// The nearest float at or below v: the conversion rounds to nearest, so step one ulp down when it went
// up (bit arithmetic instead of std::nextafter, so that the loops that use it vectorise; +0 steps to
// the negative denormal, +inf to the largest float; NaN stays NaN).
inline float round_down(double v) {
  const float f = static_cast<float>(v);
  if (!(static_cast<double>(f) > v)) return f;
  const auto bits = std::bit_cast<std::uint32_t>(f);
  const std::uint32_t down = f > 0.0F ? bits - 1U : f == 0.0F ? 0x80000001U : bits + 1U;
  return std::bit_cast<float>(down);
}

// The reference's slack of n elements, less the criterion's rounding margin (strength_margin sigma_c
// per unit strength factor), rounded down to float; returns how many are negative (plastic).
TALUS_SIMD_CLONES int reference_slacks(int n, const double* __restrict sigma1,
                                       const double* __restrict sigma3, const double* __restrict fac,
                                       const double* __restrict inv_fac, const HoekBrown rock,
                                       double strength_margin, float* __restrict out) {
  int plastic = 0;
  for (int e = 0; e < n; ++e) {
    const double v =
        element_slack(breakage::element_strength(rock, fac[e], inv_fac[e]), sigma1[e], sigma3[e]);
    out[e] = round_down(v - strength_margin * fac[e]);
    plastic += out[e] < 0.0F ? 1 : 0;
  }
  return plastic;
}

// How much possible plasticity the criterion tolerates: the screen gives up once the elements that may be
// plastic weigh `limit` (each 1, or its area with count_by_area).
struct Budget {
  bool by_area = false;
  double limit = 0.0;
};

Budget plastic_budget(const fem::BodyModel& model, const BreakageParams& params) {
  Budget b;
  b.by_area = params.count_by_area;
  if (params.criterion == Criterion::kInd) {
    // Ind needs a line, and a line needs a plastic element.
    b.limit = b.by_area ? std::numeric_limits<double>::min() : 1.0;
    return b;
  }
  if (b.by_area) {
    // Rat = plastic area / area: below rat_f while the possible area is (with room for the summation
    // order) below rat_f A.
    b.limit = params.rat_f * model.area() * (1.0 - 1e-9);
    return b;
  }
  // The smallest count with n / n_e >= rat_f, as decide() evaluates it; a break also needs n >= 1. No
  // count below rat_f n_e - 1 qualifies, so the search starts there (n_e + 1: none does).
  const int ne = model.n_elements();
  const double guess = std::floor(params.rat_f * ne) - 1.0;
  int k = guess < 1.0 ? 1 : guess < ne ? static_cast<int>(guess) : ne + 1;
  while (k <= ne && !(static_cast<double>(k) / ne >= params.rat_f)) ++k;
  b.limit = k;
  return b;
}

// The fewest elements that can weigh the budget: any n - 1 of them weigh less. By count that is the limit
// itself; by area, n - 1 elements weigh at most n - 1 times the largest element area, so n is one more
// than the largest j with j a_max below the limit (a bound: the true fewest may be more). ne + 1 or
// more: no set of elements does.
int fewest_for_budget(const fem::BodyModel& model, const Budget& b) {
  const int ne = model.n_elements();
  if (!b.by_area) return b.limit > ne ? ne + 1 : static_cast<int>(b.limit);
  const auto areas = model.areas();
  const double a_max = areas.empty() ? 0.0 : *std::max_element(areas.begin(), areas.end());
  if (!(a_max > 0.0)) return 1;
  int j = static_cast<int>(std::min(std::ceil(b.limit / a_max), static_cast<double>(ne) + 1.0));
  while (j > 0 && !(j * a_max < b.limit)) --j;
  return j + 1;
}

// The n-th smallest slack (NaN as -inf), +inf when there are fewer than n.
float nth_smallest_slack(const std::vector<float>& slack, int n, std::vector<float>& tmp) {
  if (n > static_cast<int>(slack.size())) return std::numeric_limits<float>::infinity();
  tmp.resize(slack.size());
  for (std::size_t e = 0; e < slack.size(); ++e)
    tmp[e] = std::isnan(slack[e]) ? -std::numeric_limits<float>::infinity() : slack[e];
  std::nth_element(tmp.begin(), tmp.begin() + (n - 1), tmp.end());
  return tmp[static_cast<std::size_t>(n - 1)];
}

// How far the boundary nodal forces moved from the reference's: the nodes where f_k - f_ref,k is not zero
// and, for each, |f_k - f_ref,k|, into the scratch. Returns an upper bound on the stress scale of both
// states, sum_k (|f_k| + |f_ref,k|) max_e b_ek, and sets b_max = sum_k |f_k - f_ref,k| max_e b_ek, which
// bounds every element's stress change.
double force_changes(const fem::BodyModel& model, const Bounds& bounds, const Reference& ref,
                     Scratch& scratch, double& b_max) {
  const std::vector<double>& g = scratch.analysis.ws.gb;
  const auto top = bounds.node_bounds();
  const int nb = model.n_boundary();
  scratch.change.clear();
  scratch.changed.clear();
  b_max = 0.0;
  double scale = 0.0;
  for (int k = 0; k < nb; ++k) {
    const double fx = g[2 * k], fy = g[2 * k + 1], rx = ref.gb[2 * k], ry = ref.gb[2 * k + 1];
    if (fx == 0.0 && fy == 0.0 && rx == 0.0 && ry == 0.0) continue;
    // |f| <= |f_x| + |f_y|: the margin's scale need not be tight.
    scale += (std::abs(fx) + std::abs(fy) + std::abs(rx) + std::abs(ry)) * top[k];
    const double d = std::sqrt((fx - rx) * (fx - rx) + (fy - ry) * (fy - ry));
    if (!(d > 0.0)) continue;
    scratch.change.push_back(d);
    scratch.changed.push_back(k);
    b_max += d * top[k];
  }
  return scale;
}

// acc[e] += f * col[e] over the elements, in double from the 16-bit levels of the bounds (vectorised).
TALUS_SIMD_CLONES void add_scaled(int n, const std::uint16_t* __restrict col, double f,
                                  double* __restrict acc) {
  for (int e = 0; e < n; ++e) acc[e] += f * static_cast<double>(col[e]);
}

// How much of the body may be plastic now: the number of elements whose slack, less the margin, does not
// cover their bound (NaN: possibly plastic), or their area. Branch-free; the count (an integer sum)
// vectorises.
TALUS_SIMD_CLONES int possible_count(int n, const float* __restrict slack, const double* __restrict bound,
                                     double margin) {
  int c = 0;
  for (int e = 0; e < n; ++e) c += static_cast<double>(slack[e]) - margin >= bound[e] ? 0 : 1;
  return c;
}
double possible_area(int n, const float* __restrict slack, const double* __restrict bound, double margin,
                     const double* __restrict area) {
  double a = 0.0;
  for (int e = 0; e < n; ++e) a += static_cast<double>(slack[e]) - margin >= bound[e] ? 0.0 : area[e];
  return a;
}

// Point 5 (docs/screen.md) with per-element bounds: true when fewer elements than a break needs (or less
// area) have a slack, less the margin, below B_e = sum_k change_k b_ek, the sum over the given nodes and
// their bounds on |f^_k - f_r,k| (summed in double from the 16-bit columns: the rounding, a relative
// ~1e-15, is far inside the margin).
bool too_few_possible(const fem::BodyModel& model, const Bounds& bounds, const BreakageParams& params,
                      const Reference& ref, std::span<const int> nodes, std::span<const double> change,
                      double margin, std::vector<double>& bound) {
  const int ne = model.n_elements();
  bound.assign(ne, 0.0);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (change[i] > 0.0)
      add_scaled(ne, bounds.column(nodes[i]).data(), change[i] * bounds.scale(nodes[i]), bound.data());
  const Budget budget = plastic_budget(model, params);
  const double possible =
      budget.by_area ? possible_area(ne, ref.slack.data(), bound.data(), margin, model.areas().data())
                     : possible_count(ne, ref.slack.data(), bound.data(), margin);
  return possible < budget.limit;
}

// Points 1-6 of docs/screen.md: true when the current loads (the load case) provably leave fewer plastic
// elements than a break needs. 0 also when the reference is due for renewal (docs/screen.md, "Renewal").
// Levels, cheapest first (after the contact level, level 1, which needs no load case): with two pins, the
// statics level's bounds (statics.hpp), first their B_max against the budget slack (level 2: every element
// whose slack covers B_max stays elastic, and the others are too few), then B_e of every element (level 3);
// without them, or when they do not settle it, the same two tests on the solved forces (levels 4 and 5).
// `solved` says whether scratch.ws then holds solve()'s own boundary forces (supports, no inertia), from
// which a full analysis can go on. Returns the level that proved it, 0 when none did.
int cannot_break(const fem::BodyModel& model, const Bounds& bounds, const BreakageParams& params,
                 Scratch& scratch, const Reference& ref, bool& solved) {
  const fem::LoadCase& lc = scratch.analysis.load_case;
  if (ref.pins.valid && two_pins(lc) && model.pinned_route_applies(lc)) {
    double b0 = 0.0, scale0 = 0.0;
    StaticsScratch& st = scratch.statics;
    if (tie_bound(model, bounds, lc, ref.gb, ref.pins, st, b0, scale0)) {
      const double margin0 = kRelativeMargin * scale0;
      if (static_cast<double>(ref.budget_slack) - margin0 >= b0) return 2;
      if (ref.age >= kRenewPastBudget) return 0;
      if (too_few_possible(model, bounds, params, ref, st.nodes, st.change, margin0, scratch.bound)) return 3;
    } else if (ref.age >= kRenewOtherPins) {
      return 0;
    }
  }
  if (!estimate_boundary_forces(model, lc, scratch.analysis.ws)) return 0;
  solved = !lc.inertia;
  double b_max = 0.0;
  const double scale = force_changes(model, bounds, ref, scratch, b_max);
  if (!std::isfinite(scale)) return 0;
  const double margin = kRelativeMargin * scale;
  if (static_cast<double>(ref.budget_slack) - margin >= b_max) return 4;
  return too_few_possible(model, bounds, params, ref, scratch.changed, scratch.change, margin, scratch.bound)
             ? 5
             : 0;
}

void remember(const fem::BodyModel& model, const Bounds& bounds, std::span<const ContactLoad> contacts,
              const BreakageParams& params, Scratch& scratch, const BreakageDecision& d, Reference& ref) {
  const breakage::Scratch& a = scratch.analysis;
  ref.contacts.valid = false;
  ref.contacts_missed = false;
  ref.valid = d.analysed;
  ref.age = 0;
  if (!d.analysed) return;
  ref.gb = a.ws.gb;
  const int ne = model.n_elements();
  ref.slack.resize(ne);
  // The criterion's share of the rounding margin (point 6) is taken off here, once.
  const int n_plastic =
      reference_slacks(ne, a.elements.sigma1.data(), a.elements.sigma3.data(),
                       model.strength_factors().data(), model.inverse_strength_factors().data(), params.rock,
                       kStrengthMargin * params.rock.sigma_c, ref.slack.data());
  double plastic = n_plastic;
  if (params.count_by_area) {
    const auto areas = model.areas();
    plastic = 0.0;
    for (int e = 0; e < ne; ++e) plastic += ref.slack[e] < 0.0F ? areas[e] : 0.0;
  }
  const Budget budget = plastic_budget(model, params);
  ref.hopeless = plastic >= budget.limit;
  ref.budget_slack = nth_smallest_slack(ref.slack, fewest_for_budget(model, budget), scratch.sorted_slack);
  // A hopeless reference is never screened from: its pins are not needed.
  if (ref.hopeless) {
    ref.pins.valid = false;
    return;
  }
  remember_pins(model, a.load_case, ref.gb, ref.pins);
  // The contact level is for `paper`'s two pins (contacts.hpp); a paper-roller reference has no pins
  // (two_pins), so it is screened from its solved forces only.
  if (params.support == breakage::Support::kPaper && !d.support_fallback)
    remember_contacts(model, bounds, contacts, scratch.arcs, a, ref.gb, ref.pins, ref.contacts);
}

// Level 1 (contacts.hpp): the contact level's bound against the budget slack.
// `tried`: the bound was computed (and compared with the budget slack).
bool contacts_settle(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                     const BreakageParams& params, const Scratch& scratch, const Reference& ref,
                     bool& tried) {
  if (!ref.contacts.valid || ref.contacts_missed || params.support != breakage::Support::kPaper) return false;
  double q = 0.0, scale = 0.0;
  if (!contact_bound(model, contacts, scratch.arcs, ref.pins, ref.contacts, q, scale)) return false;
  tried = true;
  return static_cast<double>(ref.budget_slack) - kRelativeMargin * scale >= q;
}

// Whether the check will try the contact level first (contacts_settle's test of the reference).
bool contact_level_first(const Reference& ref) {
  return ref.valid && !ref.hopeless && ref.contacts.valid && !ref.contacts_missed;
}

// The full analysis after the screen: the screen's boundary forces are solve()'s own
// (estimate_boundary_forces), so when it solved for them the analysis goes on from them,
// and the decision is the one breakage::analyse() gives, bit for bit.
BreakageDecision analyse_in_full(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                                 const BreakageParams& params, breakage::Scratch& a, bool solved) {
  if (!solved) return breakage::solve_and_decide(model, contacts, params, a);
  model.stresses_from_influence(a.ws);
  return breakage::decide(model, params, a);
}

}  // namespace

void prefetch(const fem::BodyModel& model, const Bounds& bounds, const Reference& ref) {
  auto ask = [](const auto& v) { prefetch_range(v.data(), v.size() * sizeof(v[0])); };
  ask(ref.patch_hints);
  // The contact level (which settles most checks when it is tried) reads its slots' own copies of the
  // node data (SlotNode), the corners and the arc lengths, and the node positions only where a patch's
  // arc choice is not proven by its hint.
  if (contact_level_first(ref)) {
    prefetch_arcs(model.boundary());
    ask(ref.contacts.slots);
    ask(ref.contacts.nodes);
    ask(ref.contacts.pin_nodes);
    return;
  }
  prefetch_boundary(model.boundary());
  if (!ref.valid || ref.hopeless) return;
  ask(bounds.node_bounds());
  ask(ref.gb);
  if (!ref.pins.valid) return;
  ask(ref.pins.tie);
  ask(ref.pins.tie_disp);
  ask(ref.pins.force_disp);
  ask(ref.pins.nodes);
}

void prefetch_fields(const fem::BodyModel& model, const Bounds& bounds, const Reference& ref) {
  model.prefetch_fields();
  prefetch_range(&bounds, sizeof(Bounds));
  prefetch_range(&ref, sizeof(Reference));
}

bool estimate_boundary_forces(const fem::BodyModel& model, const fem::LoadCase& lc, fem::Workspace& ws) {
  if (!model.has_influence()) return false;
  if (!lc.inertia) return model.solve_pinned_forces(lc, ws);
  if (!lc.constraints.empty()) return false;
  ws.gb.assign(2 * static_cast<std::size_t>(model.n_boundary()), 0.0);
  for (const auto& ld : lc.loads) fem::spread(lc, ld.patch, ld.force, ws.gb);
  return true;
}

double element_slack(const breakage::ElementStrength& k, double sigma1, double sigma3) {
  const double sc = k.sigma_c;
  const double d = sigma1 - sigma3;
  // 4 B^2 + bq B + cq <= 0 (docs/screen.md, point 4): the larger root in the form that does not cancel
  // (bq > 0).
  const double bq = 4.0 * d + k.m_b * sc;
  const double cq = d * d - k.s * sc * sc - k.m_b * sc * sigma3;
  const double disc = bq * bq - 16.0 * cq;
  const double shear_root =
      disc >= 0.0 ? -2.0 * cq / (bq + std::sqrt(disc)) : -std::numeric_limits<double>::infinity();
  return std::min(sigma3 - k.sigma_t, std::max(shear_root, -sigma1));
}

bool applies(const Bounds& bounds, const BreakageParams& params) {
  return !bounds.empty() && params.rock.a == 0.5;
}

Outcome analyse(const fem::BodyModel& model, const Bounds& bounds, std::span<const ContactLoad> contacts,
                const BreakageParams& params, Scratch& scratch, Reference& ref) {
  Outcome out;
  out.decision.n_elements = model.n_elements();
  if (contact_level_first(ref))
    prefetch_arcs(model.boundary());
  else
    prefetch_boundary(model.boundary());
  if (!breakage::loads_to_analyse(contacts, params)) return out;
  patch_arcs(model, contacts, ref.patch_hints, scratch.arcs);
  const bool applicable = applies(bounds, params);
  const bool screen = applicable && ref.valid && !ref.hopeless;
  bool solved = false, tried = false;
  out.level = screen && contacts_settle(model, contacts, params, scratch, ref, tried) ? 1 : 0;
  if (out.level == 0) {
    breakage::build_load_case(model, contacts, scratch.arcs, params, scratch.analysis);
    if (screen) out.level = cannot_break(model, bounds, params, scratch, ref, solved);
    // The miss rule (Reference::contacts_missed).
    if (tried && out.level != 2) ref.contacts_missed = true;
    if (out.level == 2) ref.contacts_missed = false;
  }
  if (out.screened()) {
    ++ref.age;
    out.decision.analysed = true;
    return out;
  }
  out.decision = analyse_in_full(model, contacts, params, scratch.analysis, solved);
  if (applicable) remember(model, bounds, contacts, params, scratch, out.decision, ref);
  return out;
}

}  // namespace talus::screen
