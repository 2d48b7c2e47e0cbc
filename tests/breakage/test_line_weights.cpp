// The line fit's weight floor (docs/fem.md): a Brazilian disc splits along its loaded diameter
// through the centre from the load at which its centre first fails to twice that load, at the particle
// default mesh and a fine one; the weights are 1 / max(SF, weight_floor) while the reported SF keeps the
// 1e-3 floor.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "breakage/analyse.hpp"
#include "geometry/polygon.hpp"

using namespace talus;
using namespace talus::breakage;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kD = 0.05, kR = kD / 2, kT = 0.01;  // a 5 cm disc, 1 cm thick

fem::BodyModel disc(int elements) {
  fem::BodyModelOptions o;
  o.mesh.target_elements = elements;
  o.elastic = {7e10, 0.17, fem::Plane::kStrain, kT};
  o.stress_influence = false;  // one analysis per load: the direct solve
  // 48 sides with a vertex at the top and the bottom (as `talus fea`'s disc), so the loads sit on corners.
  return fem::BodyModel(regular_polygon(48, kR, {}, 0.5 * kPi), o);
}

// Diametral loads P (N) at (0, +-R), each spread over 2.5 mm of the outline (D/20: the centre stresses
// are the point-load field's to about 1 %), as a DEM contact would give them; every force applied.
std::vector<ContactLoad> diametral(double p) {
  std::vector<ContactLoad> cs;
  for (double sign : {1.0, -1.0}) {
    const double half = 0.5 * 0.0025 / kR;  // half the patch's angle, rad
    const double top = sign * 0.5 * kPi;
    const Vec2 a = kR * Vec2{std::cos(top - half), std::sin(top - half)};
    const Vec2 b = kR * Vec2{std::cos(top + half), std::sin(top + half)};
    cs.push_back({Vec2{0.0, sign * (kR - 1e-4)}, Vec2{0.0, -sign * p}, a, b});
  }
  return cs;
}

BreakageParams equilibrium() {
  BreakageParams params;
  params.support = Support::kEquilibrium;
  return params;
}

// The element whose centroid is nearest the centre.
int centre_element(const fem::BodyModel& model) {
  int best = 0;
  for (int e = 1; e < model.n_elements(); ++e)
    if (length(model.centroids()[e]) < length(model.centroids()[best])) best = e;
  return best;
}

// The smallest load (to 0.5 %) at which the centre element is plastic, found by bisection (the centre's
// safety falls monotonically with the load).
double centre_onset(const fem::BodyModel& model) {
  const int c = centre_element(model);
  Scratch s;
  auto fails = [&](double p) {
    (void)analyse(model, diametral(p), equilibrium(), s);
    return s.elements.sf[c] < 1.0;
  };
  // The point-load field's centre tension 2 P / (pi D t) reaches sigma_t = 12 MPa at P0 = 9.42 kN; the
  // CST's centre is a few per cent low, so the onset lies between 0.8 P0 and 1.5 P0.
  const double p0 = 12e6 * kPi * kD * kT / 2.0;
  double lo = 0.8 * p0, hi = 1.5 * p0;
  EXPECT_FALSE(fails(lo));
  EXPECT_TRUE(fails(hi));
  while (hi - lo > 0.005 * lo) {
    const double mid = 0.5 * (lo + hi);
    (fails(mid) ? hi : lo) = mid;
  }
  return hi;
}

// How far the line is from the loaded (vertical) diameter: its angle with it, deg, and its distance from
// the centre, m.
struct Deviation {
  double angle = 0.0, offset = 0.0;
};
Deviation deviation(const Line& l) {
  return {std::asin(std::min(1.0, std::abs(l.direction.x))) * 180.0 / kPi,
          std::abs(cross(l.direction, -l.point))};
}

// The line's deviation at nine loads from the centre's onset of failure to twice it.
std::vector<Deviation> deviations(const fem::BodyModel& model, double weight_floor) {
  const double onset = centre_onset(model);
  BreakageParams params = equilibrium();
  params.weight_floor = weight_floor;
  Scratch s;
  std::vector<Deviation> out;
  for (int k = 0; k <= 8; ++k) {
    const BreakageDecision d = analyse(model, diametral(onset * (1.0 + k / 8.0)), params, s);
    EXPECT_TRUE(d.analysed && d.line);
    if (d.line) out.push_back(deviation(*d.line));
  }
  return out;
}

}  // namespace

// Within 5 degrees and D/50 at every load, at about 800 and 1200 elements. With the weights 1 / SF of
// the reference (SF floored at 1e-3) the same meshes give lines up to 17 degrees and 6 mm off (the next
// test).
TEST(LineWeights, BrazilianLineAlongTheLoadedDiameterAtFineMeshes) {
  for (int elements : {800, 1200}) {
    const std::vector<Deviation> dev = deviations(disc(elements), BreakageParams{}.weight_floor);
    ASSERT_EQ(dev.size(), 9u);
    for (std::size_t k = 0; k < dev.size(); ++k) {
      EXPECT_LT(dev[k].angle, 5.0) << elements << " elements, load " << k;
      EXPECT_LT(dev[k].offset, kD / 50) << elements << " elements, load " << k;
    }
  }
}

TEST(LineWeights, WithoutTheFloorAFewBandElementsTurnTheLine) {
  // The same loads with weights up to 1000 (the SF floor): at 1200 elements some line leaves the bounds.
  const std::vector<Deviation> dev = deviations(disc(1200), kSafetyFloor);
  double worst_angle = 0.0, worst_offset = 0.0;
  for (const Deviation& d : dev)
    worst_angle = std::max(worst_angle, d.angle), worst_offset = std::max(worst_offset, d.offset);
  EXPECT_GT(worst_angle, 10.0);
  EXPECT_GT(worst_offset, kD / 20);
}

// At the particle default (200 elements; 190 on this disc) the coarse mesh's own asymmetry turns the line
// at twice the onset by 6.5 degrees (7.0 with the 1e-3 floor; no element sits at the floor there): within
// 5 degrees and D/50 to 1.75 times the onset, within 7 degrees at twice it.
TEST(LineWeights, BrazilianLineAlongTheLoadedDiameterAtTheDefaultMesh) {
  const std::vector<Deviation> dev = deviations(disc(200), BreakageParams{}.weight_floor);
  ASSERT_EQ(dev.size(), 9u);
  for (std::size_t k = 0; k < dev.size(); ++k) {
    EXPECT_LT(dev[k].angle, k < 8 ? 5.0 : 7.0) << "load " << k;
    EXPECT_LT(dev[k].offset, kD / 50) << "load " << k;
  }
}

TEST(LineWeights, WeightsAreBoundedButTheReportedSafetyIsNot) {
  // Between the onset and twice it, some loads put elements of the band just above sigma_t at the SF
  // floor 1e-3: the first plastic element reports it, while no weight exceeds 1 / weight_floor.
  const fem::BodyModel model = disc(1200);
  const double onset = centre_onset(model);
  int floored = 0;
  for (int k = 0; k <= 8; ++k) {
    for (double floor : {0.1, 0.5}) {
      BreakageParams params = equilibrium();
      params.weight_floor = floor;
      Scratch s;
      const BreakageDecision d = analyse(model, diametral(onset * (1.0 + k / 8.0)), params, s);
      ASSERT_TRUE(d.line);
      if (d.first.sf != kSafetyFloor) continue;
      ++floored;
      // The weights as decide() forms them, from the element SFs: their weighted mean of the plastic
      // centroids is the line's point.
      double w = 0.0;
      Vec2 mean{};
      for (int e = 0; e < model.n_elements(); ++e) {
        if (!(s.elements.sf[e] < 1.0)) continue;
        const double we = 1.0 / std::max(s.elements.sf[e], floor);
        EXPECT_LE(we, 1.0 / floor);
        w += we;
        mean += we * model.centroids()[e];
      }
      EXPECT_NEAR(d.line->point.x, mean.x / w, 1e-12);
      EXPECT_NEAR(d.line->point.y, mean.y / w, 1e-12);
    }
  }
  EXPECT_GE(floored, 4);  // measured: 8 (4 of the 9 loads, each with both floors)
}
