// FE against closed forms: Brazilian disc (Frocht's point-load field) and a simply supported beam.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fem/body_model.hpp"
#include "geometry/polygon.hpp"

using namespace talus;
using namespace talus::fem;

namespace {

constexpr double kPi = std::numbers::pi;

// Stress in a disc of radius R, thickness t under diametral point loads P at (0, +-R); tension positive.
// Superposition of two Flamant solutions and a uniform tension 2P/(pi D t) (Frocht 1948).
std::array<double, 3> brazilian_exact(double p, double r, double t, Vec2 x) {
  const double d = 2.0 * r;
  const double r1 = x.x * x.x + (r - x.y) * (r - x.y), r2 = x.x * x.x + (r + x.y) * (r + x.y);
  const double k = 2.0 * p / (kPi * t);
  const double sxx = -k * ((r - x.y) * x.x * x.x / (r1 * r1) + (r + x.y) * x.x * x.x / (r2 * r2) - 1.0 / d);
  const double syy = -k * (std::pow(r - x.y, 3) / (r1 * r1) + std::pow(r + x.y, 3) / (r2 * r2) - 1.0 / d);
  const double sxy = k * ((r - x.y) * (r - x.y) * x.x / (r1 * r1) - (r + x.y) * (r + x.y) * x.x / (r2 * r2));
  return {sxx, syy, sxy};
}

struct BrazilianError {
  double centre_sxx;  // error of the element nearest the centre, relative to 2P/(pi D t)
  double centre_syy;  // the same for syy, relative to 6P/(pi D t)
  double rms;         // RMS error vs the exact field at the centroids, r < D/4, relative to 6P/(pi D t)
  int elements = 0, nodes = 0;
};

BrazilianError brazilian(int elements, int segments, bool edge_smoothing = false,
                         StressRecovery recovery = StressRecovery::kCompatible) {
  const double d = 0.05, r = d / 2, t = 0.01, p = 10e3;
  BodyModelOptions o;
  o.mesh.target_elements = elements;
  o.elastic = {7e10, 0.17, Plane::kStrain, t};
  o.stress_influence = false;
  o.edge_smoothing = edge_smoothing;
  o.stress_recovery = recovery;
  const BodyModel model(regular_polygon(segments, r, {}, kPi / 2), o);
  LoadCase lc;
  // Loads spread over D/100 of arc: the change of the centre stresses from point loads is O(alpha^2) ~ 1e-4.
  const double w = d / 100;
  for (double sign : {1.0, -1.0}) {
    const double s = model.boundary().arc_position({0.0, sign * r});
    lc.loads.push_back({model.boundary().add_arc_patch(lc, s - w / 2, s + w / 2), {0.0, -sign * p}});
  }
  lc.inertia = true;
  Workspace ws;
  EXPECT_EQ(model.solve(lc, ws, SolvePath::kDirect), SolveStatus::kOk);
  const double s0 = 2 * p / (kPi * d * t);
  BrazilianError err{0, 0, 0, model.n_elements(), model.n_nodes()};
  double sum2 = 0.0, wsum = 0.0;
  double nearest = std::numeric_limits<double>::infinity();
  for (int e = 0; e < model.n_elements(); ++e) {
    const Vec2 c = model.centroids()[e];
    const double rc = length(c);
    const auto ex = brazilian_exact(p, r, t, c);
    if (rc < nearest) {
      nearest = rc;
      err.centre_sxx = std::abs(ws.sxx[e] - s0) / s0;
      err.centre_syy = std::abs(ws.syy[e] + 3 * s0) / (3 * s0);
    }
    if (rc < d / 4) {
      const double a = model.areas()[e];
      sum2 += a * (std::pow(ws.sxx[e] - ex[0], 2) + std::pow(ws.syy[e] - ex[1], 2) +
                   std::pow(ws.sxy[e] - ex[2], 2));
      wsum += a;
    }
  }
  err.rms = std::sqrt(sum2 / wsum) / (3 * s0);
  return err;
}

}  // namespace

// The CST is stiff: at the particle default of 200 elements the centre element is about 4 % low in the
// tension 2P/(pi D t) (docs/validation.md has the table); 3 % is reached from about 800 elements on.
TEST(Brazilian, CentreStressesAtDefaultResolution) {
  const BrazilianError e = brazilian(200, 40);
  EXPECT_LT(e.centre_sxx, 0.05);
  EXPECT_LT(e.centre_syy, 0.03);
}

TEST(Brazilian, CentreStressesWithinThreePercentAt800Elements) {
  const BrazilianError e = brazilian(800, 80);
  EXPECT_LT(e.centre_sxx, 0.03);
  EXPECT_LT(e.centre_syy, 0.03);
}

// Edge-based strain smoothing (BodyModelOptions::edge_smoothing) at the default resolution meets the
// issue's 3 % for both centre stresses.
TEST(Brazilian, EdgeSmoothedCentreStressesWithinThreePercentAtDefaultResolution) {
  const BrazilianError e = brazilian(200, 40, true);
  EXPECT_LT(e.centre_sxx, 0.03);
  EXPECT_LT(e.centre_syy, 0.03);
  const BrazilianError f = brazilian(800, 80, true);
  EXPECT_LT(f.centre_sxx, 0.03);
  EXPECT_LT(f.centre_syy, 0.03);
}

TEST(Brazilian, EdgeSmoothedErrorFallsWithRefinement) {
  const BrazilianError a = brazilian(200, 40, true), b = brazilian(800, 80, true),
                       c = brazilian(3200, 160, true);
  std::printf("edge-smoothed rms error: 200 %.4f  800 %.4f  3200 %.4f\n", a.rms, b.rms, c.rms);
  std::printf("centre sxx: %.4f %.4f %.4f  syy: %.4f %.4f %.4f\n", a.centre_sxx, b.centre_sxx, c.centre_sxx,
              a.centre_syy, b.centre_syy, c.centre_syy);
  EXPECT_LT(b.rms, a.rms);
  EXPECT_LT(c.rms, b.rms);
  EXPECT_LT(c.rms, 0.6 * a.rms);
  EXPECT_LT(c.centre_sxx, a.centre_sxx);
}

// The convergence table of docs/validation.md (slow at 12800 elements, so not run by default):
//   build/bin/test_fem --gtest_also_run_disabled_tests --gtest_filter='Brazilian.DISABLED_ConvergenceTable'
TEST(Brazilian, DISABLED_ConvergenceTable) {
  for (bool smoothing : {false, true})
    for (auto [target, segments] :
         {std::pair{150, 40}, {200, 40}, {250, 40}, {300, 40}, {800, 80}, {3200, 160}, {12800, 320}}) {
      const BrazilianError e = brazilian(target, segments, smoothing);
      std::printf("| %s | %d | %d | %d | %d | %.2f %% | %.2f %% | %.2f %% |\n",
                  smoothing ? "edge-smoothed" : "CST", target, segments, e.elements, e.nodes,
                  100 * e.centre_sxx, 100 * e.centre_syy, 100 * e.rms);
    }
}

// The CST at the default 200 elements with other boundary segmentations (docs/validation.md):
//   build/bin/test_fem --gtest_also_run_disabled_tests --gtest_filter='Brazilian.DISABLED_SegmentsTable'
TEST(Brazilian, DISABLED_SegmentsTable) {
  for (int segments : {20, 24, 28, 32, 36, 40, 48}) {
    const BrazilianError e = brazilian(200, segments);
    std::printf("| %d | %d | %d | %.2f %% | %.2f %% | %.2f %% |\n", segments, e.elements, e.nodes,
                100 * e.centre_sxx, 100 * e.centre_syy, 100 * e.rms);
  }
}

const char* recovery_name(StressRecovery r) {
  return r == StressRecovery::kCompatible ? "D B u"
         : r == StressRecovery::kEdgeMean ? "edge mean"
                                          : "edge A_k-weighted";
}

// ES-FEM experiment: the Brazilian errors of every stiffness x recovery combination.
//   build/bin/test_fem --gtest_also_run_disabled_tests --gtest_filter='Brazilian.DISABLED_RecoveryTable'
TEST(Brazilian, DISABLED_RecoveryTable) {
  for (bool smoothing : {false, true})
    for (StressRecovery rec :
         {StressRecovery::kCompatible, StressRecovery::kEdgeMean, StressRecovery::kEdgeAreaWeighted})
      for (auto [target, segments] :
           {std::pair{150, 40}, {200, 40}, {250, 40}, {300, 40}, {800, 80}, {3200, 160}}) {
        const BrazilianError e = brazilian(target, segments, smoothing, rec);
        std::printf("| %s | %s | %d | %d | %d | %.2f %% | %.2f %% | %.2f %% |\n",
                    smoothing ? "edge-smoothed" : "CST", recovery_name(rec), target, segments, e.elements,
                    100 * e.centre_sxx, 100 * e.centre_syy, 100 * e.rms);
      }
}

TEST(Brazilian, ErrorFallsWithRefinement) {
  const BrazilianError a = brazilian(200, 40), b = brazilian(800, 80), c = brazilian(3200, 160);
  std::printf("brazilian rms error: 200 %.4f  800 %.4f  3200 %.4f\n", a.rms, b.rms, c.rms);
  std::printf("centre sxx: %.4f %.4f %.4f  syy: %.4f %.4f %.4f\n", a.centre_sxx, b.centre_sxx, c.centre_sxx,
              a.centre_syy, b.centre_syy, c.centre_syy);
  EXPECT_LT(b.rms, a.rms);
  EXPECT_LT(c.rms, b.rms);
  EXPECT_LT(c.rms, 0.6 * a.rms);
}

namespace {

// The beam of the tests below, centred on the origin: load P down over h/10 at mid-span on the top, a pin
// at the bottom-left corner and a roller (vertical support) at the bottom-right corner.
LoadCase simply_supported(const BodyModel& model, double span, double h, double p) {
  LoadCase lc;
  const double s_load = model.boundary().arc_position({0.0, h / 2});
  lc.loads.push_back({model.boundary().add_arc_patch(lc, s_load - h / 20, s_load + h / 20), {0.0, -p}});
  const double s_left = model.boundary().arc_position({-span / 2, -h / 2}),
               s_right = model.boundary().arc_position({span / 2, -h / 2});
  const int left = model.boundary().add_arc_patch(lc, s_left, s_left);
  const int right = model.boundary().add_arc_patch(lc, s_right, s_right);
  lc.constraints.push_back({left, {1.0, 0.0}});
  lc.constraints.push_back({left, {0.0, 1.0}});
  lc.constraints.push_back({right, {0.0, 1.0}});
  return lc;
}

}  // namespace

class Beam : public ::testing::TestWithParam<bool> {};

TEST_P(Beam, BendingStressesMatchBeamTheoryAwayFromLoadAndSupports) {
  // Simply supported, span L, depth h, central load P: M(x) = P x / 2 for x < L/2 from a support and
  // sigma_xx = -M y / I with I = t h^3 / 12 (tension at the bottom). L/h = 8 so that x = L/4 is two depths
  // from both the support and the load (Saint-Venant: the flexure solution holds there).
  const double span = 0.04, h = 0.005, t = 0.01, p = 1000.0;
  BodyModelOptions o;
  o.mesh.element_size = h / 16;  // sixteen elements through the depth
  o.elastic = {7e10, 0.17, Plane::kStress, t};
  o.stress_influence = false;
  o.edge_smoothing = GetParam();
  const BodyModel model(rectangle(span, h), o);
  const LoadCase lc = simply_supported(model, span, h, p);
  Workspace ws;
  ASSERT_EQ(model.solve(lc, ws, SolvePath::kDirect), SolveStatus::kOk);
  EXPECT_NEAR(ws.reactions[1] + ws.reactions[2], p, 1e-9 * p);
  const double inertia = t * h * h * h / 12;
  int checked = 0;
  for (int e = 0; e < model.n_elements(); ++e) {
    const Vec2 c = model.centroids()[e];
    const double x = span / 2 - std::abs(c.x);  // distance from the nearer support
    if (std::abs(x - span / 4) > h / 2) continue;
    const double m = p * x / 2;
    const double fibre = m * (h / 2) / inertia;
    const double beam = -m * c.y / inertia;
    EXPECT_NEAR(ws.sxx[e], beam, 0.05 * fibre) << c.x << " " << c.y;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

INSTANTIATE_TEST_SUITE_P(CstAndEdgeSmoothed, Beam, ::testing::Bool());

// ES-FEM experiment: the beam of Beam.BendingStresses... for every stiffness x recovery, at 16 and at
// 4 elements through the depth: the largest |sxx - beam| / fibre stress over the checked band.
//   build/bin/test_fem --gtest_also_run_disabled_tests --gtest_filter='BeamRecovery.DISABLED_Table'
TEST(BeamRecovery, DISABLED_Table) {
  const double span = 0.04, h = 0.005, t = 0.01, p = 1000.0;
  for (int through : {16, 8, 4})
    for (bool smoothing : {false, true})
      for (StressRecovery rec :
           {StressRecovery::kCompatible, StressRecovery::kEdgeMean, StressRecovery::kEdgeAreaWeighted}) {
        BodyModelOptions o;
        o.mesh.element_size = h / through;
        o.elastic = {7e10, 0.17, Plane::kStress, t};
        o.stress_influence = false;
        o.edge_smoothing = smoothing;
        o.stress_recovery = rec;
        const BodyModel model(rectangle(span, h), o);
        const LoadCase lc = simply_supported(model, span, h, p);
        Workspace ws;
        ASSERT_EQ(model.solve(lc, ws, SolvePath::kDirect), SolveStatus::kOk);
        const double inertia = t * h * h * h / 12;
        double worst = 0.0, sum2 = 0.0;
        int checked = 0;
        for (int e = 0; e < model.n_elements(); ++e) {
          const Vec2 c = model.centroids()[e];
          const double x = span / 2 - std::abs(c.x);
          if (std::abs(x - span / 4) > h / 2) continue;
          const double m = p * x / 2;
          const double fibre = m * (h / 2) / inertia;
          const double err = (ws.sxx[e] - (-m * c.y / inertia)) / fibre;
          worst = std::max(worst, std::abs(err));
          sum2 += err * err;
          ++checked;
        }
        // Mid-span bottom fibre: sigma_max = 3 P L / (2 t h^2), against the element nearest (0, -h/2).
        int bottom = 0;
        double best = std::numeric_limits<double>::infinity();
        for (int e = 0; e < model.n_elements(); ++e) {
          const double d = length(model.centroids()[e] - Vec2{0.0, -h / 2});
          if (d < best) best = d, bottom = e;
        }
        const double cy = model.centroids()[bottom].y;
        const double at_centroid = 3 * p * span / (2 * t * h * h) * (-cy / (h / 2));
        std::printf("| %d | %s | %s | %d | %d | %.2f %% | %.2f %% | %.3f |\n", through,
                    smoothing ? "edge-smoothed" : "CST", recovery_name(rec), model.n_elements(), checked,
                    100 * worst, 100 * std::sqrt(sum2 / checked), ws.sxx[bottom] / at_centroid);
      }
}
