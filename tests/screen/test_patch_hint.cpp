// Patch hints: the arc searches and the arcs (and so the load case) placed with them are the ones placed
// without, bit for bit, along random walks of points and of contacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/rng.hpp"
#include "geometry/polygon.hpp"
#include "screen/patch_hint.hpp"

using namespace talus;
using namespace talus::breakage;
using talus::screen::patch_arcs;
using talus::screen::PatchHint;

namespace {

// A convex particle (the breakage tests' own), 10 mm thick; the patch placement needs no loads.
fem::BodyModel particle_model() {
  const Polygon poly{{-0.006, -0.005}, {0.005, -0.006}, {0.008, 0.002}, {0.001, 0.007}, {-0.007, 0.003}};
  fem::BodyModelOptions o;
  o.elastic.thickness = 0.01;
  return fem::BodyModel(poly, o);
}

}  // namespace

// arc_position with a hint must give the full search's value bit for bit, however far the point moved
// from the hint's: random walks of points on the outline, just off it (either side) and through the
// interior (where the nearest corner run changes across the corners' bisectors), at step sizes from
// 1e-9 to 1e-2 of the perimeter, from corners and from anywhere, with jumps. Both of the hinted search's
// paths must occur: a walk that never uses the hint proves nothing about it.
TEST(PatchHints, HintedArcSearchGivesTheFullSearchBitForBit) {
  const Polygon body{{-0.011, -0.009}, {0.012, -0.01}, {0.016, 0.004}, {0.003, 0.013}, {-0.013, 0.006}};
  fem::BodyModelOptions o;
  o.mesh.target_elements = 180;
  const fem::BodyModel model(body, o);
  const double p = model.boundary().perimeter();
  Rng rng(7);
  int hinted = 0, searched = 0;
  for (int walk = 0; walk < 120; ++walk) {
    const double step = p * std::pow(10.0, -rng.uniform(2.0, 9.0));
    // 0: on the outline, 1: within 1e-6 m of it, 2: anywhere in the body's box
    const int kind = walk % 3;
    screen::ArcHint hint;
    // every other walk starts at a corner, where the nearest run changes
    double s =
        walk % 2 == 0 ? model.boundary().arc_position(body[walk / 2 % body.size()]) : rng.uniform(0.0, p);
    Vec2 x = model.boundary().point(s);
    if (kind == 2 && walk % 2 == 1) x = {rng.uniform(-0.013, 0.016), rng.uniform(-0.01, 0.013)};
    for (int i = 0; i < 300; ++i) {
      if (rng.uniform() < 0.02) {  // a jump: the hint is then far from the point
        s = rng.uniform(0.0, p);
        x = model.boundary().point(s);
      } else if (kind == 2) {
        x += Vec2{rng.uniform(-step, step), rng.uniform(-step, step)};
      } else {
        s += rng.uniform(-step, step);
        x = model.boundary().point(s);
      }
      const Vec2 q = kind == 1 ? x + Vec2{rng.uniform(-1e-6, 1e-6), rng.uniform(-1e-6, 1e-6)} : x;
      const screen::ArcHint before = hint;
      const double got = screen::arc_position(model.boundary(), q, hint),
                   want = model.boundary().arc_position(q);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want))
          << "walk " << walk << " step " << i;
      // The full search refreshes the hint with the point: an unchanged hint was used.
      const bool used = before.run >= 0 && hint.at == before.at && !(q == before.at);
      hinted += used ? 1 : 0;
      searched += used ? 0 : 1;
    }
  }
  EXPECT_GT(hinted, 10000);
  EXPECT_GT(searched, 2000);
}

// With hints (PatchHint), the arcs and so the load case must be the ones without, bit for bit, at
// every check of a body whose contacts move: random walks of four contacts (crossing points on the
// outline, near each other or far apart, their centroid near one arc's middle or near the bisector of
// the two middles, where the choice of arc flips), steps from 1e-9 to 1e-2 of the perimeter, with
// jumps; and point contacts, whose one arc search uses the first hint. Both of the hinted choice's paths
// must occur.
TEST(PatchHints, HintedPatchesAreTheUnhintedOnes) {
  const fem::BodyModel model = particle_model();
  const double p = model.boundary().perimeter();
  Rng rng(31);
  Scratch plain, hinted;
  int carried = 0, decided = 0, flips = 0, point_hinted = 0;
  for (int walk = 0; walk < 60; ++walk) {
    const double step = p * std::pow(10.0, -rng.uniform(2.0, 9.0));
    BreakageParams params;
    params.support = walk % 2 == 0 ? Support::kPaper : Support::kEquilibrium;
    struct Walker {
      double s, width, tau;  // zone from s to s + width (m); centroid off the middles' bisector (0)
    };
    std::vector<Walker> walkers(4);
    for (std::size_t c = 0; c < walkers.size(); ++c) {
      // half of them start within 1e-2 .. 1e-9 of a tie, either side
      const double tau = c % 2 == 0
                             ? (rng.uniform() < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -rng.uniform(2.0, 9.0))
                             : rng.uniform(-0.5, 0.5);
      // every fourth walk, one point contact (no zone: the crossing points coincide)
      const double width = c == 3 && walk % 4 == 0 ? 0.0 : rng.uniform(0.01, 0.6) * p;
      walkers[c] = {rng.uniform(0.0, p), width, tau};
    }
    std::vector<PatchHint> hints;
    std::vector<PatchArc> arcs;
    std::vector<bool> last(4, false);
    for (int i = 0; i < 200; ++i) {
      std::vector<ContactLoad> contacts;
      for (std::size_t c = 0; c < walkers.size(); ++c) {
        Walker& w = walkers[c];
        if (rng.uniform() < 0.02) w.s = rng.uniform(0.0, p);
        w.s += rng.uniform(-step, step);
        if (w.width > 0.0) w.width = std::clamp(w.width + rng.uniform(-step, step), 1e-6 * p, 0.9 * p);
        w.tau = std::clamp(w.tau + rng.uniform(-step, step) / p, -0.5, 0.5);
        const Vec2 za = model.boundary().point(w.s), zb = model.boundary().point(w.s + w.width);
        const Vec2 m_ab = model.boundary().point(w.s + 0.5 * w.width),
                   m_ba = model.boundary().point(w.s + w.width + 0.5 * (p - w.width));
        // tau = -0.5: at the first arc's middle, 0: on the bisector, 0.5: at the second's
        const Vec2 x = 0.5 * (m_ab + m_ba) + w.tau * (m_ba - m_ab);
        const double angle = static_cast<double>(c) + 0.1 * i;
        contacts.push_back({x, {std::cos(angle), std::sin(angle)}, za, zb});
      }
      hints.resize(contacts.size());
      const std::vector<PatchHint> before = hints;
      ASSERT_TRUE(build_load_case(model, contacts, params, plain));
      patch_arcs(model, contacts, hints, arcs);
      ASSERT_TRUE(build_load_case(model, contacts, arcs, params, hinted));
      const fem::LoadCase &a = plain.load_case, &b = hinted.load_case;
      ASSERT_EQ(a.entries.size(), b.entries.size()) << walk << " " << i;
      for (std::size_t e = 0; e < a.entries.size(); ++e) {
        ASSERT_EQ(a.entries[e].bnode, b.entries[e].bnode) << walk << " " << i;
        ASSERT_EQ(a.entries[e].weight, b.entries[e].weight) << walk << " " << i;
      }
      ASSERT_EQ(a.patches.size(), b.patches.size());
      for (std::size_t k = 0; k < a.patches.size(); ++k) ASSERT_EQ(a.patches[k].mean, b.patches[k].mean);
      ASSERT_EQ(a.loads.size(), b.loads.size());
      ASSERT_EQ(a.constraints.size(), b.constraints.size());
      for (std::size_t c = 0; c < contacts.size(); ++c) {
        if (walkers[c].width == 0.0) {  // a point contact: its arc search refreshes the first hint
          point_hinted += before[c].a.run >= 0 && hints[c].a.at == before[c].a.at &&
                          !(contacts[c].point == before[c].a.at);
          continue;
        }
        // the choice is refreshed with the centroid: an unchanged one was carried over
        const bool used = before[c].gap != 0.0 && hints[c].point == before[c].point &&
                          !(contacts[c].point == before[c].point);
        carried += used ? 1 : 0;
        decided += used ? 0 : 1;
        const bool ab = hints[c].gap > 0.0;
        flips += i > 0 && ab != last[c] ? 1 : 0;
        last[c] = ab;
      }
    }
  }
  EXPECT_GT(carried, 20000);
  EXPECT_GT(decided, 2000);
  EXPECT_GT(flips, 100);  // the choice changed along the walks
  EXPECT_GT(point_hinted, 1000);
}
