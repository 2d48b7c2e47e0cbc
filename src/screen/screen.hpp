#pragma once
// The breakage screen: a proof, cheaper than the analysis, that a body cannot break under its current
// loads. The DEM checks every loaded particle at every step, but a particle's loads change little from
// one step to the next and most particles are far from breaking; the screen compares the current loads
// with those of the particle's last full analysis (its reference) and skips the analysis when no change
// that small can make enough elements plastic. A skipped particle gets exactly the decision the full
// analysis would give (no break), so results do not change.
//
// Why it is a proof (hats: the current state; no hats: the reference; |.| on a tensor: spectral norm).
// 1. Linearity. Loads, support reactions and (with equilibrium support) the d'Alembert body force are in
//    equilibrium, so the element stresses are those of the boundary nodal forces f_k alone when every
//    unit force is balanced by the body's inertia (inertia relief: the balancing body force of the sum is
//    the sum of the balancing body forces, and it is zero for a self-equilibrated set). So
//    sigma^_e - sigma_e = sum_k S_ek (f^_k - f_k), where S_ek (3 x 2) is the stress at element e per unit
//    force at boundary node k, and |sigma^_e - sigma_e| <= B_e = sum_k |f^_k - f_k| b_ek, with b_ek >=
//    max_{|u|=1} |S_ek u| cached with the body model (screen::Bounds). Whatever the supports (the pins
//    `paper` chooses, `paper-roller`'s pin and roller), this holds: the supports only decide the
//    reactions, and the reactions are part of f.
// 2. Eigenvalues are 1-Lipschitz in the spectral norm (Weyl): |sigma^_e - sigma_e| <= B implies
//    sigma1^ <= sigma1 + B and sigma3^ >= sigma3 - B (compression positive).
// 3. Monotonicity of the criterion (a = 0.5). An element is not plastic iff sigma3 >= sigma_t and, when
//    sigma1 > 0 and sigma3 > sigma_t, sigma1 <= max(sigma1f(sigma3), 0). Call a point (s1c, s3c) safe if
//    s3c >= sigma_t and (s1c <= 0 or s1c <= sigma1f(s3c)). Then every stress with sigma1' <= s1c and
//    sigma3' >= s3c is not plastic: sigma3' >= sigma_t, and if sigma1' > 0 then s1c > 0, so sigma1' <=
//    s1c <= sigma1f(s3c) <= sigma1f(sigma3'), sigma1f being increasing on [sigma_t, inf). So if the corner
//    (sigma1 + B, sigma3 - B) is safe, no stress within B of sigma_e is plastic.
// 4. The slack of an element: the largest B for which that corner is safe. Tension: B <= sigma3 -
//    sigma_t. Shear: sigma1 + B <= 0, or D + 2B <= sigma_c sqrt(s + m_b (sigma3 - B) / sigma_c) with
//    D = sigma1 - sigma3 >= 0. Both sides of the latter are >= 0 (the bracket is, by the tension bound),
//    so square it: 4B^2 + (4D + m_b sigma_c) B + D^2 - s sigma_c^2 - m_b sigma_c sigma3 <= 0, which holds
//    on [0, B*] with B* the larger root (the quadratic is convex; B* < 0 when the element already fails
//    in shear). slack = min(sigma3 - sigma_t, max(B*, -sigma1)), with sigma_c and sigma_t scaled by the
//    element's strength factor.
// 5. Counting. If fewer elements than the criterion needs have slack_e < B_e, fewer are plastic now, so
//    Rat < Rat_F (count: fewer than the smallest n with n / n_e >= Rat_F; area: their area below
//    Rat_F A). With "ind" a break needs a plastic element, so the screen skips only when no element can
//    be plastic; "both" needs Rat, as "rat".
// 6. Rounding. The analysis computes stresses from single-precision influence data (~1e-6 of the load's
//    stress scale sum_k |f_k| max_e b_ek), the screen estimates the current reactions by another route
//    (equal to round-off), and the criterion is evaluated in floating point; every B_e is increased by a
//    margin of 1e-4 of the stress scales of both states plus 1e-6 sigma_c (tested: the stress error stays
//    below 1e-5 of the scale).
// Five levels keep it cheap. For a body held by two pins, the contact level (contacts.hpp) bounds
// B_max = sum_k |f^_k - f_k| max_e b_ek, which bounds every B_e, per contact slot without building the
// load case; when it is below the reference's budget slack only elements of smaller slack can turn
// plastic, and they are too few (level 1). Otherwise the load case is built and the statics level
// (statics.hpp) bounds the change of every node's force without solving for the reactions: its
// B_max against the budget slack (level 2), then B_e of every element summed at once over the nodes the
// loads and pins touch (level 3). Without two pins, or when none settles it, the reactions are solved and
// the same two tests run on the solved forces (levels 4 and 5): the only levels for `paper-roller`, for
// paper's pin and roller on two contacts, and (with the loads alone) for `equilibrium`.
// Renewal. Whether a check is screened or analysed in full changes no decision, so when to renew the
// reference (analyse in full, and keep that analysis) is a matter of speed alone. A reference that the
// cheap levels no longer serve is renewed instead of being screened from at the costlier ones: when the
// current pins are not the reference's (the contact and statics levels do not apply: every later check
// would need a support solve until the reference changes) once it has served kRenewOtherPins checks, and
// when neither budget test of levels 1 and 2 settles a check once it has served kRenewPastBudget (both for
// bodies on two pins; the others have no cheap level to return to). The ages bound the cost of a body
// whose weakest contacts keep trading places: at most one full analysis per that many screened checks.
#include <span>
#include <vector>

#include "breakage/analyse.hpp"
#include "breakage/hoek_brown.hpp"
#include "screen/bounds.hpp"
#include "screen/contacts.hpp"
#include "screen/patch_hint.hpp"
#include "screen/statics.hpp"

namespace talus::screen {

// How many levels the proof has (Outcome::level 1 .. kLevels).
inline constexpr int kLevels = 5;

// Renewal ages (docs/screen.md, "Renewal"), in checks screened from the reference: a reference whose pins
// are no longer the current ones is renewed after kRenewOtherPins, one that neither budget test settles
// after kRenewPastBudget.
inline constexpr int kRenewOtherPins = 4;
inline constexpr int kRenewPastBudget = 16;

// What the screen keeps of a body between checks: its last full analysis (the reference) and the patch
// hints of its contacts.
struct Reference {
  bool valid = false;
  std::vector<double> gb;    // boundary nodal forces: loads + support reactions, N (2 n_b)
  std::vector<float> slack;  // per element, Pa, less the criterion's rounding margin, rounded down
                             // (negative: plastic)
  // The elements with negative slack (plastic in the reference) weigh at least what a break needs: no
  // change of the loads can make their slack cover it, so the screen cannot succeed from this
  // reference (a particle that broke, or whose split was vetoed), and is not tried.
  bool hopeless = false;
  // The budget slack: the n-th smallest of `slack`, n the fewest elements that can weigh what a break
  // needs (any n - 1 of them weigh less; +inf when no n does). When every element's stress change is
  // below it (less the margin), only elements of smaller slack can have turned plastic, and they are
  // too few for a break. With n = 1 (criterion "ind") it is the smallest slack. NaN slacks count as -inf.
  float budget_slack = 0.0F;
  // The reference's pins, when it was analysed with two (the statics level, statics.hpp).
  PinnedReference pins;
  // And its contact slots, for the contact level (contacts.hpp).
  ContactReference contacts;
  // At a check screened from this reference, the contact level's bound exceeded the budget slack and so
  // did the statics level's: the loads are far from the reference, so the contact level is not tried
  // while they stay there (speed only). A miss that the statics level, a little tighter, settles is not
  // one. The mark is cleared when the reference is renewed or when the statics level settles a check
  // again (docs/screen.md, "Renewal").
  bool contacts_missed = false;
  int age = 0;  // checks screened from it since it was made (renewal)
  // Not part of the reference: per contact slot, what its patch placement found at the body's last
  // check (speed only, refreshed at every check).
  std::vector<PatchHint> patch_hints;
};

// The screen's work space, one per thread; it holds the analysis's own.
struct Scratch {
  breakage::Scratch analysis;
  std::vector<breakage::PatchArc> arcs;  // the current contacts' patch arcs
  // The boundary nodes where f - f_ref is not zero and, for each of them, |f - f_ref| (N); per element
  // the bound B_e of its stress change (Pa).
  std::vector<double> change;
  std::vector<int> changed;
  std::vector<double> bound;
  std::vector<float> sorted_slack;  // the reference's slacks, partly sorted (its budget slack)
  StaticsScratch statics;           // the statics level's (statics.hpp)
};

// A screened check: the decision breakage::analyse() gives, or, when the screen proved that the body
// cannot break, {analysed, no break, n_elements} and the level of the proof that settled it: 1 the contact
// level against the budget slack, 2 the statics bound against the budget slack, 3 the statics bounds per
// element (all three for two pins, without a support solve), 4 the budget slack on the solved forces, 5
// the per-element bounds of the solved forces. The level is work, not result: it tells where the checks'
// time goes.
struct Outcome {
  breakage::BreakageDecision decision;
  int level = 0;  // 0: analysed in full
  bool screened() const { return level > 0; }
};

// The boundary nodal forces ws.gb (loads + support reactions) of a load case, as the screen takes them:
// with supports solve_forces() itself, bit for bit, when solve() takes the pinned route, so that a check
// the screen cannot skip goes on from them without solving again; with inertia the loads alone (the body
// force that balances them is implied by the inertia-relief bounds). False where neither applies.
bool estimate_boundary_forces(const fem::BodyModel& model, const fem::LoadCase& lc, fem::Workspace& ws);

// The largest spectral-norm change of an element's stress that cannot make it plastic (point 4 above;
// Hoek-Brown with a = 0.5), Pa. Negative when the element is plastic.
double element_slack(const breakage::ElementStrength& k, double sigma1, double sigma3);

// Whether the screen can work for a body with these bounds and these parameters: the bounds were built
// (the model keeps influence data) and the criterion has a = 0.5.
bool applies(const Bounds& bounds, const breakage::BreakageParams& params);

// Hints, with no effect on any result, for a check of a model in main memory. prefetch() asks the memory
// system for what a screened check of this body reads first (the boundary data its patches need, the
// nodes' stress bounds, the reference's forces and its statics data): called for the next body while one
// is being checked, its cache misses overlap with that check's work. prefetch_fields() asks for the
// body's own fields that prefetch() reads first (the arrays' bounds), one body earlier still.
void prefetch(const fem::BodyModel& model, const Bounds& bounds, const Reference& ref);
void prefetch_fields(const fem::BodyModel& model, const Bounds& bounds, const Reference& ref);

// Breakage analysis with the screen in front: breakage::analyse()'s decision, except that a body `ref`
// proves unbreakable gets {analysed, no break} and the level of the proof, with nothing else computed.
// After a full analysis `ref` holds it. Like analyse(), the decision depends only on its arguments.
// `bounds` are the model's (Bounds::into, at its construction).
Outcome analyse(const fem::BodyModel& model, const Bounds& bounds,
                std::span<const breakage::ContactLoad> contacts, const breakage::BreakageParams& params,
                Scratch& scratch, Reference& ref);

}  // namespace talus::screen
