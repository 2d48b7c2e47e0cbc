// Patch test, elastic displacements and equilibrium of loads and reactions (docs/validation.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/rng.hpp"
#include "fem/body_model.hpp"
#include "geometry/polygon.hpp"

using namespace talus;
using namespace talus::fem;

namespace {

// Uniform tractions sigma . n on every edge of a convex polygon (tension-positive components, Pa).
void uniform_stress_loads(const BodyModel& model, std::span<const Vec2> poly, double sxx, double syy,
                          double sxy, double t, LoadCase& lc) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const double len = length(b - a);
    const Vec2 n = normalized(Vec2{b.y - a.y, a.x - b.x});  // outward for counter-clockwise order
    const Vec2 traction{sxx * n.x + sxy * n.y, sxy * n.x + syy * n.y};
    const double s0 = model.boundary().arc_position(a + 1e-9 * (b - a));
    const int p = model.boundary().add_arc_patch(lc, s0 - 1e-9 * len, s0 - 1e-9 * len + len);
    lc.loads.push_back({p, traction * (len * t)});
  }
}

BodyModelOptions options(int elements) {
  BodyModelOptions o;
  o.mesh.target_elements = elements;
  o.elastic = {7e10, 0.17, Plane::kStrain, 0.01};
  o.influence_float = false;  // exactness tests; single precision is checked against the direct path
  return o;
}

// The influence path and a direct solve of one load case with loads (one wrapping past boundary node 0,
// one a point force) and three constraints give the same stresses, to `tol` of the largest |syy|.
void expect_influence_matches_direct(const BodyModel& model, double tol) {
  LoadCase lc;
  const double s = model.boundary().perimeter();
  const int p0 = model.boundary().add_arc_patch(lc, 0.9 * s, 1.03 * s);  // wraps past node 0
  const int p1 = model.boundary().add_arc_patch(lc, 0.3 * s, 0.3 * s);   // point force
  const int p2 = model.boundary().add_arc_patch(lc, 0.55 * s, 0.6 * s);
  lc.loads.push_back({p0, {500.0, 1200.0}});
  lc.loads.push_back({p1, {-100.0, -700.0}});
  lc.constraints.push_back({p2, {1.0, 0.0}});
  lc.constraints.push_back({p2, {0.0, 1.0}});
  lc.constraints.push_back({p1, normalized(Vec2{0.3, 1.0})});
  Workspace a, b;
  ASSERT_EQ(model.solve(lc, a, SolvePath::kInfluence), SolveStatus::kOk);
  ASSERT_EQ(model.solve(lc, b, SolvePath::kDirect), SolveStatus::kOk);
  double smax = 0.0;
  for (int e = 0; e < model.n_elements(); ++e) smax = std::max(smax, std::abs(b.syy[e]));
  for (int e = 0; e < model.n_elements(); ++e) {
    EXPECT_NEAR(a.sxx[e], b.sxx[e], tol * smax);
    EXPECT_NEAR(a.syy[e], b.syy[e], tol * smax);
    EXPECT_NEAR(a.sxy[e], b.sxy[e], tol * smax);
  }
}

}  // namespace

class PatchTest : public ::testing::TestWithParam<bool> {};

TEST_P(PatchTest, UniformStressOnIrregularMesh) {
  const Polygon body{{-0.011, -0.009}, {0.012, -0.01}, {0.016, 0.004}, {0.003, 0.013}, {-0.013, 0.006}};
  BodyModelOptions o = options(150);
  o.edge_smoothing = GetParam();  // CST and edge-smoothed stiffness
  const BodyModel model(body, o);
  const double sxx = -3e6, syy = -8e6, sxy = 1.5e6;
  for (SolvePath path : {SolvePath::kInfluence, SolvePath::kDirect}) {
    for (bool inertia : {false, true}) {
      LoadCase lc;
      uniform_stress_loads(model, body, sxx, syy, sxy, 0.01, lc);
      lc.inertia = inertia;
      Workspace ws;
      ASSERT_EQ(model.solve(lc, ws, path), SolveStatus::kOk);
      for (int e = 0; e < model.n_elements(); ++e) {
        EXPECT_NEAR(ws.sxx[e], sxx, 1e-10 * 8e6);
        EXPECT_NEAR(ws.syy[e], syy, 1e-10 * 8e6);
        EXPECT_NEAR(ws.sxy[e], sxy, 1e-10 * 8e6);
      }
      // The loads are self-equilibrated: the body force balancing them is zero to round-off.
      EXPECT_NEAR(ws.body[0] * model.area(), 0.0, 1e-12 * 8e6 * 0.03 * 0.01);
    }
  }
}

TEST_P(PatchTest, DisplacementsOfCompressedRectangle) {
  // Plane strain: shortening q H / E' and lateral growth nu' q W / E' with E' = E/(1-nu^2), nu' = nu/(1-nu).
  const double w = 0.025, h = 0.05, t = 0.01, q = 10e6, e = 7e10, nu = 0.2;
  const Polygon body = rectangle(w, h);
  BodyModelOptions o = options(200);
  o.elastic.poisson = nu;
  o.elastic.youngs = e;
  o.edge_smoothing = GetParam();
  const BodyModel model(body, o);
  LoadCase lc;
  uniform_stress_loads(model, body, 0.0, -q, 0.0, t, lc);
  Workspace ws;
  ASSERT_EQ(model.solve(lc, ws, SolvePath::kDirect), SolveStatus::kOk);
  const double ep = e / (1 - nu * nu), nup = nu / (1 - nu);
  const auto& nodes = model.mesh().nodes;
  // Corner nodes: the three held DOFs may leave a small rigid rotation in u, which cancels between nodes
  // on the same vertical (for the shortening) or the same horizontal (for the widening).
  int top = -1, bottom = -1, left = -1, right = -1;
  for (int i = 0; i < model.n_nodes(); ++i) {
    if (nodes[i] == Vec2{-w / 2, h / 2}) top = i;
    if (nodes[i] == Vec2{-w / 2, -h / 2}) bottom = left = i;
    if (nodes[i] == Vec2{w / 2, -h / 2}) right = i;
  }
  ASSERT_TRUE(top >= 0 && bottom >= 0 && left >= 0 && right >= 0);
  EXPECT_NEAR(ws.u[2 * top + 1] - ws.u[2 * bottom + 1], -q * h / ep, 1e-10 * q * h / ep);
  EXPECT_NEAR(ws.u[2 * right] - ws.u[2 * left], nup * q * w / ep, 1e-10 * q * h / ep);
}

INSTANTIATE_TEST_SUITE_P(CstAndEdgeSmoothed, PatchTest, ::testing::Bool());

TEST(Equilibrium, LoadsAndReactionsBalanceForEverySupport) {
  const Polygon body = regular_polygon(6, 0.01, {}, 0.2);
  for (int variant = 0; variant < 6; ++variant) {
    BodyModelOptions o = options(200);
    o.edge_smoothing = variant >= 3;
    const BodyModel model(body, o);
    const int mode = variant % 3;
    for (SolvePath path : {SolvePath::kInfluence, SolvePath::kDirect}) {
      LoadCase lc;
      const double s = model.boundary().perimeter();
      const int p0 = model.boundary().add_arc_patch(lc, 0.05 * s, 0.08 * s);
      const int p1 = model.boundary().add_arc_patch(lc, 0.40 * s, 0.44 * s);
      const int p2 = model.boundary().add_arc_patch(lc, 0.71 * s, 0.73 * s);
      lc.loads.push_back({p0, {-300.0, 800.0}});
      if (mode == 0) {  // "given": a pin and a roller
        lc.constraints.push_back({p1, {1.0, 0.0}});
        lc.constraints.push_back({p1, {0.0, 1.0}});
        lc.constraints.push_back({p2, normalized(Vec2{1.0, 1.0})});
      } else if (mode == 1) {  // "paper": two pinned contacts
        for (int p : {p1, p2}) {
          lc.constraints.push_back({p, {1.0, 0.0}});
          lc.constraints.push_back({p, {0.0, 1.0}});
        }
      } else {  // "equilibrium": all forces loads, inertia balances
        lc.loads.push_back({p1, {100.0, -200.0}});
        lc.inertia = true;
      }
      Workspace ws;
      ASSERT_EQ(model.solve(lc, ws, path), SolveStatus::kOk);
      const Eigen::VectorXd g = model.nodal_forces(ws);
      double fx = 0, fy = 0, m = 0;
      for (int i = 0; i < model.n_nodes(); ++i) {
        fx += g[2 * i];
        fy += g[2 * i + 1];
        m += cross(model.mesh().nodes[i], {g[2 * i], g[2 * i + 1]});
      }
      EXPECT_NEAR(fx, 0.0, 1e-12 * 1000);
      EXPECT_NEAR(fy, 0.0, 1e-12 * 1000);
      EXPECT_NEAR(m, 0.0, 1e-12 * 1000 * 0.01);
      if (path == SolvePath::kDirect) {
        // K u = g at every DOF, including the three held ones: no hidden reaction anywhere.
        const Eigen::VectorXd r = model.internal_forces(ws.u) - g;
        EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9 * 1000) << mode;
        // the supports hold: weighted mean displacement along each direction is zero
        for (const auto& c : lc.constraints) {
          const Patch& pa = lc.patches[c.patch];
          double v = 0.0;
          for (int i = pa.begin; i < pa.end; ++i) {
            const int n = model.mesh().boundary[lc.entries[i].bnode];
            v += lc.entries[i].weight * (c.direction.x * ws.u[2 * n] + c.direction.y * ws.u[2 * n + 1]);
          }
          EXPECT_NEAR(v, 0.0, 1e-18);
        }
      }
    }
  }
}

TEST(Equilibrium, InfluenceAndDirectPathsAgree) {
  const Polygon body{{0.0, 0.0}, {0.02, 0.001}, {0.024, 0.014}, {0.008, 0.02}, {-0.004, 0.01}};
  for (int variant = 0; variant < 8; ++variant) {
    BodyModelOptions o = options(200);
    o.influence_float = variant % 2 == 1;
    o.influence_displacement = variant % 4 >= 2;
    o.edge_smoothing = variant >= 4;
    const int precision = variant % 4;
    const BodyModel model(body, o);
    // single precision: ~1e-7 relative for S, ~1e-6 for U (stresses are differences of displacements)
    const double tol = precision == 1 ? 1e-6 : precision == 3 ? 2e-5 : 1e-9;
    expect_influence_matches_direct(model, tol);
  }
}

TEST(Equilibrium, MechanismAndUnbalancedAreReported) {
  const BodyModel model(rectangle(0.02, 0.01), options(100));
  LoadCase lc;
  const int p0 = model.boundary().add_arc_patch(lc, 0.0, 0.01);
  lc.loads.push_back({p0, {0.0, 10.0}});
  Workspace ws;
  EXPECT_EQ(model.solve(lc, ws), SolveStatus::kUnbalanced);
  lc.constraints.push_back({p0, {1.0, 0.0}});  // one direction only: rotation and y remain free
  EXPECT_EQ(model.solve(lc, ws), SolveStatus::kMechanism);
}

TEST(Patches, WeightsSumToOneAndMeanIsArcCentre) {
  const BodyModel model(rectangle(0.04, 0.02), options(200));
  LoadCase lc;
  const double s = model.boundary().perimeter();
  for (double s0 : {0.01, 0.3 * s, 0.95 * s}) {
    const int p = model.boundary().add_arc_patch(lc, s0, s0 + 0.006);
    double w = 0.0;
    for (int i = lc.patches[p].begin; i < lc.patches[p].end; ++i) w += lc.entries[i].weight;
    EXPECT_NEAR(w, 1.0, 1e-14);
    // on a straight part of the outline the resultant of a uniform traction acts at the arc's middle
    const Vec2 mid = model.boundary().point(s0 + 0.003);
    if (model.boundary().tangent(s0) == model.boundary().tangent(s0 + 0.006)) {
      EXPECT_NEAR(lc.patches[p].mean.x, mid.x, 1e-14);
      EXPECT_NEAR(lc.patches[p].mean.y, mid.y, 1e-14);
    }
  }
}

TEST(Patches, BoundaryLookupMatchesABinarySearchBitForBit) {
  // Boundary::point() finds the edge of an arc position from a proportional guess; it must land on the
  // edge std::upper_bound finds, for positions on nodes, next to them, around the loop and beyond it.
  const Polygon body{{-0.011, -0.009}, {0.012, -0.01}, {0.016, 0.004}, {0.003, 0.013}, {-0.013, 0.006}};
  const BodyModel model(body, options(180));
  const auto& nodes = model.mesh().nodes;
  const auto& loop = model.mesh().boundary;
  const int nb = model.n_boundary();
  std::vector<double> arc(nb + 1, 0.0);
  for (int k = 0; k < nb; ++k) arc[k + 1] = arc[k] + length(nodes[loop[(k + 1) % nb]] - nodes[loop[k]]);
  const double p = model.boundary().perimeter();
  ASSERT_EQ(arc[nb], p);
  auto reference = [&](double s) {
    double local = std::fmod(s, p);
    if (local < 0.0) local += p;
    const int k = std::clamp(
        static_cast<int>(std::upper_bound(arc.begin(), arc.end(), local) - arc.begin()) - 1, 0, nb - 1);
    const double xi = std::clamp((local - arc[k]) / (arc[k + 1] - arc[k]), 0.0, 1.0);
    const Vec2 a = nodes[loop[k]], b = nodes[loop[(k + 1) % nb]];
    return a + xi * (b - a);
  };
  std::vector<double> probes;
  for (int k = 0; k <= nb; ++k)
    for (double d : {-1e-12, 0.0, 1e-12}) probes.push_back(arc[k] + d * p);
  for (int i = 0; i < 2000; ++i) probes.push_back((-1.0 + 3.0 * i / 2000.0) * p);
  for (double s : probes) {
    const Vec2 got = model.boundary().point(s), want = reference(s);
    EXPECT_EQ(got.x, want.x) << s;
    EXPECT_EQ(got.y, want.y) << s;
  }
}

// ES-FEM: the edge-smoothed stress recoveries (BodyModelOptions::stress_recovery) keep a uniform
// stress exactly (each element's weights sum to 1), and the influence paths (S and U, double and single)
// agree with the direct path for them as for D B u.
TEST(SmoothedRecovery, PatchTestAndPathsAgree) {
  const Polygon body{{-0.011, -0.009}, {0.012, -0.01}, {0.016, 0.004}, {0.003, 0.013}, {-0.013, 0.006}};
  for (StressRecovery rec : {StressRecovery::kEdgeMean, StressRecovery::kEdgeAreaWeighted})
    for (int variant = 0; variant < 8; ++variant) {
      BodyModelOptions o = options(200);
      o.influence_float = variant % 2 == 1;
      o.influence_displacement = variant % 4 >= 2;
      o.edge_smoothing = variant >= 4;
      o.stress_recovery = rec;
      const int precision = variant % 4;
      const BodyModel model(body, o);
      const double tol = precision == 1 ? 1e-6 : precision == 3 ? 2e-5 : 1e-9;
      {
        const double sxx = -3e6, syy = -8e6, sxy = 1.5e6;
        LoadCase lc;
        uniform_stress_loads(model, body, sxx, syy, sxy, 0.01, lc);
        lc.inertia = true;
        for (SolvePath path : {SolvePath::kInfluence, SolvePath::kDirect}) {
          Workspace ws;
          ASSERT_EQ(model.solve(lc, ws, path), SolveStatus::kOk);
          const double ptol = precision % 2 == 1 && path == SolvePath::kInfluence ? tol : 1e-10;
          for (int e = 0; e < model.n_elements(); ++e) {
            EXPECT_NEAR(ws.sxx[e], sxx, ptol * 8e6);
            EXPECT_NEAR(ws.syy[e], syy, ptol * 8e6);
            EXPECT_NEAR(ws.sxy[e], sxy, ptol * 8e6);
          }
        }
      }
      expect_influence_matches_direct(model, tol);
    }
}
