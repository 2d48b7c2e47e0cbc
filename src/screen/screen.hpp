#pragma once
// The breakage screen: a proof, cheaper than the analysis, that a body cannot break under its current
// loads. It compares them with those of the body's last full analysis (its reference) and skips the
// analysis when no change that small can make enough elements plastic: a skipped body gets exactly the
// decision the full analysis would give (no break), and a body it cannot settle is analysed in full, bit
// for bit as breakage::analyse(). The proof, its five levels, the renewal of references and the hints:
// docs/screen.md.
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

// The largest spectral-norm change of an element's stress that cannot make it plastic (docs/screen.md,
// point 4; Hoek-Brown with a = 0.5), Pa. Negative when the element is plastic.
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
