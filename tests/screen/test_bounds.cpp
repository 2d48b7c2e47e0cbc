// The breakage screen's data of a body model: the stress bounds b_ek hold for any equilibrated load, the
// cheap estimate of the boundary forces equals solve_forces(), the two-pin route test from the patch
// means is the load case's own, and the single-precision influence data stays inside the screen's
// rounding margin.
#include <gtest/gtest.h>

#include "random_body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rng.hpp"
#include "fem/body_model.hpp"
#include "geometry/polygon.hpp"
#include "screen/screen.hpp"

using namespace talus;
using namespace talus::fem;
using talus::screen::Bounds;

namespace {

using talus_test::random_body;

BodyModelOptions options(Rng& rng, int variant) {
  BodyModelOptions o;
  o.mesh.target_elements = 120 + 40 * (variant % 3);
  o.elastic.thickness = 0.01;
  o.edge_smoothing = variant % 4 == 3;
  if (variant % 2 == 1)
    o.mesh.zones.push_back({rectangle(0.003, 0.02, {rng.uniform(-0.002, 0.002), 0.0}), 0.3});
  return o;
}

// Spectral norm of a symmetric 2x2 tensor.
double spectral(double sxx, double syy, double sxy) {
  return std::abs(0.5 * (sxx + syy)) + std::hypot(0.5 * (sxx - syy), sxy);
}

// A random contact-like patch load on an arc of the boundary.
void add_random_load(const BodyModel& m, Rng& rng, LoadCase& lc, double force) {
  const double s = rng.uniform(0.0, m.boundary().perimeter()),
               len = rng.uniform(0.0, 0.1) * m.boundary().perimeter();
  const Vec2 f = force * Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
  lc.loads.push_back({m.boundary().add_arc_patch(lc, s, s + len), f});
}

// Random load cases of the kinds the breakage analysis builds: loads balanced by the body's inertia, two
// pins (each held in x and y), and pin + roller.
LoadCase random_case(const BodyModel& m, Rng& rng, int kind) {
  LoadCase lc;
  const int n = rng.uniform_int(1, 4);
  for (int k = 0; k < n; ++k) add_random_load(m, rng, lc, rng.uniform(10.0, 2000.0));
  if (kind == 0) {
    lc.inertia = true;
    return lc;
  }
  const double p = m.boundary().perimeter(), s1 = rng.uniform(0.0, p), s2 = s1 + rng.uniform(0.25, 0.75) * p;
  const int a = m.boundary().add_arc_patch(lc, s1, s1 + rng.uniform(0.0, 0.05) * p);
  const int b = m.boundary().add_arc_patch(lc, s2, s2 + rng.uniform(0.0, 0.05) * p);
  lc.constraints.push_back({a, {1.0, 0.0}});
  lc.constraints.push_back({a, {0.0, 1.0}});
  if (kind == 1) {
    lc.constraints.push_back({b, {1.0, 0.0}});
    lc.constraints.push_back({b, {0.0, 1.0}});
  } else {
    lc.constraints.push_back({b, m.boundary().tangent(s2)});
  }
  return lc;
}

// sum_k |f_k| b_ek for the boundary nodal forces gb.
double bound_of(const Bounds& bounds, const std::vector<double>& gb, int e) {
  double b = 0.0;
  for (std::size_t k = 0; 2 * k < gb.size(); ++k)
    b += std::hypot(gb[2 * k], gb[2 * k + 1]) * bounds.bound(static_cast<int>(k), e);
  return b;
}

}  // namespace

TEST(ScreenBounds, BoundsCoverTheStressOfEveryEquilibratedLoad) {
  Rng rng(3);
  for (int body = 0; body < 8; ++body) {
    Bounds bounds;
    const BodyModel model(random_body(rng), options(rng, body), Bounds::into(bounds));
    ASSERT_FALSE(bounds.empty());
    const auto top = bounds.node_bounds();
    int tight = 0;
    for (int trial = 0; trial < 30; ++trial) {
      const LoadCase lc = random_case(model, rng, trial % 3);
      Workspace ws;
      ASSERT_EQ(model.solve(lc, ws, SolvePath::kDirect), SolveStatus::kOk);
      for (int e = 0; e < model.n_elements(); ++e) {
        const double s = spectral(ws.sxx[e], ws.syy[e], ws.sxy[e]);
        const double b = bound_of(bounds, ws.gb, e);
        ASSERT_LE(s, b * (1.0 + 1e-9)) << body << " " << trial << " " << e;
        if (s > 0.5 * b) ++tight;
        // The per-node maximum is above the element's own bound.
        for (int k = 0; k < model.n_boundary(); ++k) ASSERT_LE(bounds.bound(k, e), top[k]);
      }
    }
    EXPECT_GT(tight, 0) << "the bound is never within a factor 2 of the stress";
  }
}

TEST(ScreenBounds, UnitForceAtOneNodeReachesItsBound) {
  // A single unit force balanced by the inertia: its stress at each element is within the bound, and at
  // the element where the bound is largest it is not far below (the bound is a maximum over directions).
  Rng rng(5);
  Bounds bounds;
  const BodyModel model(random_body(rng), options(rng, 0), Bounds::into(bounds));
  for (int k = 0; k < model.n_boundary(); k += 3) {
    double best = 0.0;
    for (double angle = 0.0; angle < std::numbers::pi; angle += std::numbers::pi / 32) {
      LoadCase lc;
      lc.loads.push_back({model.boundary().add_node_patch(lc, k), {std::cos(angle), std::sin(angle)}});
      lc.inertia = true;
      Workspace ws;
      ASSERT_EQ(model.solve(lc, ws, SolvePath::kDirect), SolveStatus::kOk);
      for (int e = 0; e < model.n_elements(); ++e) {
        const double s = spectral(ws.sxx[e], ws.syy[e], ws.sxy[e]);
        ASSERT_LE(s, bounds.bound(k, e) * (1.0 + 1e-9));
        best = std::max(best, s);
      }
    }
    EXPECT_GT(best, 0.6 * bounds.node_bounds()[k]) << k;
  }
}

TEST(ScreenBounds, EstimatedBoundaryForcesEqualSolveForces) {
  // The screen's boundary forces are solve()'s own, bit for bit (a check the screen cannot skip goes on
  // from them), and they agree with the independent route: a back-substitution per constraint and a
  // rank-revealing LU of the saddle-point system (SolvePath::kDirect).
  Rng rng(7);
  for (int body = 0; body < 6; ++body) {
    const BodyModel model(random_body(rng), options(rng, body));
    for (int trial = 0; trial < 30; ++trial) {
      const LoadCase lc = random_case(model, rng, trial % 3);
      Workspace a, b, c;
      ASSERT_TRUE(screen::estimate_boundary_forces(model, lc, a)) << body << " " << trial;
      ASSERT_EQ(model.solve_forces(lc, b), SolveStatus::kOk);
      ASSERT_EQ(model.solve_forces(lc, c, SolvePath::kDirect), SolveStatus::kOk);
      EXPECT_EQ(a.gb, b.gb) << body << " " << trial;
      EXPECT_EQ(a.reactions, b.reactions) << body << " " << trial;
      double top = 0.0, diff = 0.0;
      for (std::size_t j = 0; j < c.gb.size(); ++j) {
        top = std::max(top, std::abs(c.gb[j]));
        diff = std::max(diff, std::abs(a.gb[j] - c.gb[j]));
      }
      EXPECT_LE(diff, 1e-10 * top) << body << " " << trial;
    }
  }
}

TEST(ScreenBounds, EstimateDeclinesNearMechanisms) {
  Rng rng(9);
  const BodyModel model(random_body(rng), options(rng, 0));
  LoadCase lc;
  add_random_load(model, rng, lc, 100.0);
  const int a = model.boundary().add_arc_patch(lc, 0.001, 0.0012);
  const int b =
      model.boundary().add_arc_patch(lc, 0.001, 0.0012);  // the same place: rotation about it is free
  lc.constraints = {{a, {1.0, 0.0}}, {a, {0.0, 1.0}}, {b, {1.0, 0.0}}, {b, {0.0, 1.0}}};
  Workspace ws;
  EXPECT_FALSE(screen::estimate_boundary_forces(model, lc, ws));
  lc.constraints.clear();  // loads without supports or inertia: nothing to estimate
  EXPECT_FALSE(screen::estimate_boundary_forces(model, lc, ws));
  BodyModelOptions o = options(rng, 0);
  o.stress_influence = false;  // no influence data, no bounds
  Bounds bounds;
  const BodyModel direct(random_body(rng), o, Bounds::into(bounds));
  EXPECT_TRUE(bounds.empty());
  EXPECT_FALSE(screen::applies(bounds, {}));
}

TEST(ScreenBounds, TwoPinRouteTestIsTheLoadCasesOwn) {
  // The breakage screen's contact level asks pinned_route_applies of two pins' directions and patch means
  // where the analysis asks it of the load case: the answers must agree for pins anywhere on the
  // boundary, from far apart to the same place (a mechanism), and the test must say both yes and no.
  Rng rng(61);
  int yes = 0, no = 0;
  for (int body = 0; body < 8; ++body) {
    const BodyModel model(random_body(rng), options(rng, 0));
    const double p = model.boundary().perimeter();
    for (int trial = 0; trial < 200; ++trial) {
      const double s1 = rng.uniform(0.0, p);
      // Gaps from a third of the perimeter down to 1e-12 of it, and none.
      const double gap = trial % 10 == 0 ? 0.0 : p * std::pow(10.0, rng.uniform(-12.0, -0.5));
      LoadCase lc;
      const int a = model.boundary().add_arc_patch(lc, s1, s1 + 0.01 * p);
      const int b = model.boundary().add_arc_patch(lc, s1 + gap, s1 + gap + 0.01 * p);
      lc.constraints = {{a, {1.0, 0.0}}, {a, {0.0, 1.0}}, {b, {1.0, 0.0}}, {b, {0.0, 1.0}}};
      const bool applies = model.pinned_route_applies(lc);
      const Vec2 held[4] = {{1.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}, {0.0, 1.0}};
      const Vec2 at[4] = {lc.patches[a].mean, lc.patches[a].mean, lc.patches[b].mean, lc.patches[b].mean};
      EXPECT_EQ(model.pinned_route_applies(held, at), applies) << body << " " << trial;
      ++(applies ? yes : no);
    }
  }
  EXPECT_GT(yes, 100);
  EXPECT_GT(no, 100);
}

TEST(ScreenBounds, SinglePrecisionStressesStayInsideTheScreenMargin) {
  // The screen allows 1e-4 of the stress scale sum_k |f_k| max_e b_ek for the rounding of the analysis's
  // stresses; the single-precision influence data must stay well inside it.
  Rng rng(13);
  for (int body = 0; body < 6; ++body) {
    BodyModelOptions o = options(rng, body);
    const Polygon poly = random_body(rng);
    Bounds bounds;
    const BodyModel fast(poly, o, Bounds::into(bounds));
    o.stress_influence = false;
    const BodyModel exact(poly, o);
    const auto top = bounds.node_bounds();
    for (int trial = 0; trial < 20; ++trial) {
      Rng copy = rng;
      const LoadCase lc = random_case(fast, rng, trial % 3);
      const LoadCase same = random_case(exact, copy, trial % 3);
      Workspace a, b;
      ASSERT_EQ(fast.solve(lc, a), SolveStatus::kOk);
      ASSERT_EQ(exact.solve(same, b), SolveStatus::kOk);
      double scale = 0.0, err = 0.0;
      for (int k = 0; k < fast.n_boundary(); ++k) scale += std::hypot(a.gb[2 * k], a.gb[2 * k + 1]) * top[k];
      for (int e = 0; e < fast.n_elements(); ++e)
        err = std::max(err, spectral(a.sxx[e] - b.sxx[e], a.syy[e] - b.syy[e], a.sxy[e] - b.sxy[e]));
      EXPECT_LT(err, 1e-5 * scale) << body << " " << trial;
    }
  }
}
