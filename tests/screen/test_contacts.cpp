// The breakage screen's contact level against the pinned solve it stands in for: over random bodies and
// drifting zones and forces (point contacts among them), its bound always covers the solved forces'
// change (an independent route: the saddle-point solve of fem::BodyModel), and it is close to the
// statics level's bound, which places every patch.
#include <gtest/gtest.h>

#include "contact_loads.hpp"
#include "nodal_change.hpp"
#include "random_body.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "breakage/analyse.hpp"
#include "core/rng.hpp"
#include "screen/contacts.hpp"
#include "screen/patch_hint.hpp"
#include "screen/statics.hpp"

using namespace talus;
using namespace talus::breakage;
using namespace talus::screen;

namespace {

using Contact = talus_test::BoundaryContact;
using talus_test::loads_of;
using talus_test::solved_change;

// A reference as the screen makes it: the load case with hints, its pinned solve, the pins and slots.
struct Made {
  breakage::Scratch scratch;
  std::vector<PatchHint> hints;
  std::vector<double> f;
  PinnedReference pins;
  ContactReference slots;
};

bool make_reference(const fem::BodyModel& model, const Bounds& bounds, const std::vector<ContactLoad>& loads,
                    Made& r) {
  const BreakageParams params;  // paper supports
  std::vector<PatchArc> arcs;
  patch_arcs(model, loads, r.hints, arcs);
  if (!build_load_case(model, loads, arcs, params, r.scratch)) return false;
  if (model.solve_forces(r.scratch.load_case, r.scratch.ws) != fem::SolveStatus::kOk) return false;
  r.f = r.scratch.ws.gb;
  remember_pins(model, r.scratch.load_case, r.f, r.pins);
  remember_contacts(model, bounds, loads, arcs, r.scratch, r.f, r.pins, r.slots);
  return r.pins.valid && r.slots.valid;
}

// The contact level's bound for `loads`, their arcs placed with the hints.
bool bound(const fem::BodyModel& model, const std::vector<ContactLoad>& loads, std::vector<PatchHint>& hints,
           const Made& ref, double& q, double& scale) {
  std::vector<PatchArc> arcs;
  patch_arcs(model, loads, hints, arcs);
  return contact_bound(model, loads, arcs, ref.pins, ref.slots, q, scale);
}

}  // namespace

TEST(ScreenContacts, BoundCoversTheSolvedForcesAndIsNearTheStaticsBound) {
  Rng rng(47);
  const BreakageParams params;
  int applied = 0, early = 0, near = 0, with_point = 0;
  for (int body = 0; body < 16; ++body) {
    Bounds bounds;
    const fem::BodyModel model(talus_test::random_body(rng), {}, Bounds::into(bounds));
    const int n = rng.uniform_int(3, 6);
    std::vector<Contact> cs;
    for (int k = 0; k < n; ++k) {
      const double half =
          k == 1 && body % 2 == 0 ? 0.0 : rng.uniform(0.003, 0.03) * model.boundary().perimeter();
      cs.push_back({model.boundary().perimeter() * (k + rng.uniform(0.2, 0.8)) / n, half,
                    rng.uniform(200.0, 3000.0) * Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)}});
    }
    Made ref;
    ASSERT_TRUE(make_reference(model, bounds, loads_of(model, cs), ref)) << body;
    std::vector<PatchHint> hints = ref.hints;
    breakage::Scratch full;
    StaticsScratch statics;
    // Drifts from 1e-4 to 3e-2 of each force, and of the perimeter (a tenth) for the zones, compounding.
    for (int step = 0; step < 60; ++step) {
      const double rel = std::pow(10.0, rng.uniform(-4.0, -1.5));
      for (Contact& c : cs) {
        c.force += rel * length(c.force) * Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
        c.s += rel * 0.1 * model.boundary().perimeter() * rng.uniform(-1.0, 1.0);
        if (c.half > 0.0) c.half *= 1.0 + rel * rng.uniform(-1.0, 1.0);
      }
      const std::vector<ContactLoad> loads = loads_of(model, cs);
      double q = 0.0, scale = 0.0;
      if (!bound(model, loads, hints, ref, q, scale)) continue;
      ASSERT_TRUE(build_load_case(model, loads, params, full));
      ASSERT_TRUE(two_pins(full.load_case) && model.pinned_route_applies(full.load_case));
      ASSERT_EQ(model.solve_forces(full.load_case, full.ws), fem::SolveStatus::kOk);
      const double exact = solved_change(bounds, full.ws.gb, ref.f);
      // The solve rounds at ~1e-16 of the forces: 1e-12 of the scale is room for it, nothing more.
      EXPECT_LE(exact, q + 1e-12 * scale) << body << " " << step;
      ++applied;
      with_point += body % 2 == 0 ? 1 : 0;
      double b_max = 0.0, scale0 = 0.0;
      ASSERT_TRUE(tie_bound(model, bounds, full.load_case, ref.f, ref.pins, statics, b_max, scale0));
      // Within ten steps of the reference the changes are small: the two bounds should be close.
      if (step < 10) {
        ++early;
        near += q <= 1.5 * b_max ? 1 : 0;
      }
    }
  }
  EXPECT_GT(applied, 400) << "the contact level hardly applied: the test would prove little";
  EXPECT_GT(with_point, 150) << "too few checks with a point contact";
  EXPECT_GT(near, 7 * early / 10) << "the bound is far looser than the statics level's";
  std::printf(
      "applied %d times (%d with a point contact); in the first ten steps %d times, within 1.5x of"
      " the statics bound %d\n",
      applied, with_point, early, near);
}

TEST(ScreenContacts, OnlyForTheReferencesSlotsAndPins) {
  Rng rng(53);
  Bounds bounds;
  const fem::BodyModel model(talus_test::random_body(rng), {}, Bounds::into(bounds));
  const double p = model.boundary().perimeter();
  std::vector<Contact> cs = {{0.1 * p, 0.01 * p, {400.0, 100.0}},
                             {0.4 * p, 0.01 * p, {-300.0, 200.0}},
                             {0.7 * p, 0.01 * p, {-2000.0, -900.0}},
                             {0.9 * p, 0.01 * p, {1900.0, 600.0}}};
  Made ref;
  ASSERT_TRUE(make_reference(model, bounds, loads_of(model, cs), ref));
  double q = 0.0, scale = 0.0;
  std::vector<PatchHint> hints = ref.hints;
  // The same contacts: it applies, and bounds no change by (nearly) nothing.
  ASSERT_TRUE(bound(model, loads_of(model, cs), hints, ref, q, scale));
  EXPECT_LE(q, 1e-6 * scale);
  // A zone that moved off its slot's range: the level does not apply.
  std::vector<Contact> moved = cs;
  moved[2].s += 0.1 * p;
  EXPECT_FALSE(bound(model, loads_of(model, moved), hints, ref, q, scale));
  // The pins (the two weakest) are no longer the reference's.
  std::vector<Contact> swapped = cs;
  swapped[0].force *= 20.0;
  EXPECT_FALSE(bound(model, loads_of(model, swapped), hints, ref, q, scale));
  // Another number of contacts.
  std::vector<Contact> more = cs;
  more.push_back({0.55 * p, 0.01 * p, {10.0, 10.0}});
  std::vector<PatchHint> more_hints(more.size());
  EXPECT_FALSE(bound(model, loads_of(model, more), more_hints, ref, q, scale));
}
