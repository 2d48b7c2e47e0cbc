// Whole-body breakage: the beam breaks at mid-span or in its weak zone; analyse() with contact loads in
// both support modes; balance, degenerate inputs and thread independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "breakage/analyse.hpp"
#include "core/rng.hpp"
#include "fem/stress.hpp"
#include "geometry/polygon.hpp"

using namespace talus;
using namespace talus::breakage;

namespace {

constexpr double kSpan = 0.04, kDepth = 0.01, kT = 0.01;

fem::BodyModelOptions beam_options(std::vector<fem::WeakZone> zones) {
  fem::BodyModelOptions o;
  o.mesh.target_elements = 800;
  o.mesh.zones = std::move(zones);
  o.elastic = {7e10, 0.17, fem::Plane::kStrain, kT};
  return o;
}

// Three-point bending: central load P on top over 2 mm, pin at bottom left, roller at bottom right.
// Bottom face runs from left to right in the counter-clockwise arc length.
BreakageDecision bend(const fem::BodyModel& model, double p, Scratch& s) {
  fem::LoadCase& lc = s.load_case;
  lc.clear();
  const double sl = model.boundary().arc_position({0.0, kDepth / 2});
  lc.loads.push_back({model.boundary().add_arc_patch(lc, sl - 0.001, sl + 0.001), {0.0, -p}});
  const double s_left = model.boundary().arc_position({-kSpan / 2, -kDepth / 2});
  const double s_right = model.boundary().arc_position({kSpan / 2, -kDepth / 2});
  // Supports spread over 2 mm of the bottom face at each end (a point reaction would crush its corner).
  const int left = model.boundary().add_arc_patch(lc, s_left, s_left + 0.002);
  const int right = model.boundary().add_arc_patch(lc, s_right - 0.002, s_right);
  lc.constraints = {{left, {1.0, 0.0}}, {left, {0.0, 1.0}}, {right, {0.0, 1.0}}};
  EXPECT_EQ(model.solve(lc, s.ws), fem::SolveStatus::kOk);
  BreakageParams params;  // reference rock: sigma_t = -12 MPa
  return decide(model, params, s);
}

double x_at_mid_depth(const Line& l) {
  return l.kind == FitKind::kX ? l.b : -l.b / l.m;
}

}  // namespace

TEST(Beam, BreaksAlongNearVerticalLineAtMidSpan) {
  const fem::BodyModel model(rectangle(kSpan, kDepth), beam_options({}));
  Scratch s;
  // sigma_max = 3 P L / (2 t h^2) = 36 MPa at P = 600 N: three times the tensile strength. (At lower loads
  // the plastic band along the bottom is so flat that the X-fit's slope S_xy / S_yy is poorly determined.)
  const BreakageDecision d = bend(model, 600.0, s);
  ASSERT_TRUE(d.analysed);
  ASSERT_GT(d.n_plastic, 5);
  EXPECT_EQ(d.first.mode, FailureMode::kTensile);
  EXPECT_NEAR(d.first.centroid.y, -kDepth / 2, kDepth / 5);  // the bottom fibre fails first
  ASSERT_TRUE(d.line);
  EXPECT_EQ(d.line_source, LineSource::kFit);
  EXPECT_LT(std::abs(d.line->direction.x), std::sin(7.0 * std::numbers::pi / 180));
  EXPECT_NEAR(x_at_mid_depth(*d.line), 0.0, kSpan / 20);
  EXPECT_GT(d.ind, 0.0);
  EXPECT_NEAR(d.load_sum.y, 0.0, 1e-9 * 400);
}

TEST(Beam, LineMovesIntoOffCentreWeakZone) {
  // Zone 6..10 mm right of mid-span at 20 % strength; P such that the intact mid-span does not fail
  // (sigma_max = 10 MPa < 12 MPa) while the zone, at 60-80 % of that moment, fails (2.4 MPa strength).
  const fem::BodyModel model(rectangle(kSpan, kDepth),
                             beam_options({{rectangle(0.004, 0.02, {0.008, 0.0}), 0.2}}));
  Scratch s;
  const BreakageDecision d = bend(model, 10e6 / 60000.0, s);
  ASSERT_GT(d.n_plastic, 3);
  for (int e = 0; e < model.n_elements(); ++e)
    if (s.elements.sf[e] < 1.0) {
      EXPECT_LT(model.strength_factors()[e], 1.0);  // only weak elements fail
    }
  ASSERT_TRUE(d.line);
  const double x = x_at_mid_depth(*d.line);
  EXPECT_GT(x, 0.006);
  EXPECT_LT(x, 0.010);
  EXPECT_LT(std::abs(d.line->direction.x), std::sin(15.0 * std::numbers::pi / 180));
}

TEST(Beam, NoPlasticElementMeansNoBreak) {
  const fem::BodyModel model(rectangle(kSpan, kDepth), beam_options({}));
  Scratch s;
  const BreakageDecision d = bend(model, 50.0, s);  // 3 MPa << 12 MPa
  EXPECT_TRUE(d.analysed);
  EXPECT_EQ(d.n_plastic, 0);
  EXPECT_FALSE(d.breaks);
  EXPECT_FALSE(d.line);
  EXPECT_GT(d.first.sf, 1.0);
}

namespace {

// A convex particle with three contacts in equilibrium-ish balance, in its own frame.
struct Particle {
  Polygon poly{{-0.006, -0.005}, {0.005, -0.006}, {0.008, 0.002}, {0.001, 0.007}, {-0.007, 0.003}};
  std::vector<ContactLoad> contacts;
  explicit Particle(double f) {
    // Each contact zone is a short chord of one edge around a point on it.
    auto contact = [&](int edge, double t, Vec2 force) {
      const Vec2 a = poly[edge], b = poly[(edge + 1) % poly.size()];
      const Vec2 p = a + t * (b - a);
      const Vec2 half = 0.04 * (b - a);
      const Vec2 inward = 0.0001 * normalized(perp(b - a));
      contacts.push_back({p + inward, force, p - half, p + half});
    };
    contact(0, 0.5, f * Vec2{0.05, 1.0});    // bottom
    contact(2, 0.5, f * Vec2{-0.5, -0.6});   // top right
    contact(3, 0.5, f * Vec2{0.45, -0.42});  // top left
  }
};

// The test particle's FE model, 10 mm thick (the patch placement tests need no loads).
fem::BodyModel particle_model() {
  fem::BodyModelOptions o;
  o.elastic.thickness = 0.01;
  return fem::BodyModel(Particle(1.0).poly, o);
}

}  // namespace

TEST(Analyse, BothSupportModesBalanceAndAgreeAcrossPaths) {
  const Particle part(20e3);
  fem::BodyModelOptions o;
  o.elastic.thickness = 0.01;
  fem::BodyModelOptions od = o;
  od.stress_influence = false;
  const fem::BodyModel fast(part.poly, o), direct(part.poly, od);
  for (Support sup : {Support::kPaper, Support::kEquilibrium}) {
    BreakageParams params;
    params.support = sup;
    Scratch a, b;
    const BreakageDecision da = analyse(fast, part.contacts, params, a);
    const BreakageDecision db = analyse(direct, part.contacts, params, b);
    ASSERT_TRUE(da.analysed && db.analysed);
    EXPECT_FALSE(da.support_fallback);
    EXPECT_NEAR(da.load_sum.x, 0.0, 1e-9 * 20e3);
    EXPECT_NEAR(da.load_sum.y, 0.0, 1e-9 * 20e3);
    EXPECT_EQ(da.n_plastic, db.n_plastic);
    // (the index may differ between paths when two elements tie to round-off; the SF may not)
    // single-precision influence data: stresses to ~1e-6 relative
    EXPECT_NEAR(b.elements.sf[da.first.element], da.first.sf, 2e-5 * da.first.sf);
    EXPECT_NEAR(da.first.sf, db.first.sf, 2e-5 * da.first.sf);
    EXPECT_GT(da.n_plastic, 0);
  }
}

TEST(Analyse, PaperPinsTheTwoWeakestContacts) {
  Particle part(20e3);
  part.contacts[0].force = 1.8 * part.contacts[0].force;  // now the strongest; contacts 1 and 2 are pinned
  const fem::BodyModel model(part.poly, {});
  Scratch s;
  BreakageParams params;
  const BreakageDecision d = analyse(model, part.contacts, params, s);
  ASSERT_TRUE(d.analysed);
  ASSERT_EQ(s.load_case.loads.size(), 1u);
  EXPECT_EQ(s.load_case.loads[0].force, part.contacts[0].force);
  EXPECT_EQ(s.load_case.constraints.size(), 4u);
  // the two pins carry the whole of the load
  EXPECT_NEAR(d.load_sum.x, 0.0, 1e-9 * 36e3);
  EXPECT_NEAR(d.load_sum.y, 0.0, 1e-9 * 36e3);
}

TEST(Analyse, DegenerateContactSets) {
  const Particle part(20e3);
  const fem::BodyModel model(part.poly, {});
  Scratch s;
  BreakageParams paper;
  EXPECT_FALSE(analyse(model, {}, paper, s).analysed);
  EXPECT_FALSE(analyse(model, std::span(part.contacts).first(1), paper, s).analysed);  // paper needs 2
  // Two contacts: pin + roller; the roller's tangential force is replaced by the reaction.
  std::vector<ContactLoad> two{part.contacts[0], part.contacts[0]};
  two[1].point = -two[0].point;
  two[1].zone_a = Vec2{0.003, 0.007 - 0.0001} + Vec2{-0.0003, 0.0};
  two[1].zone_b = Vec2{0.003, 0.007 - 0.0001} + Vec2{0.0003, 0.0};
  two[1].point = Vec2{0.003, 0.0069};
  two[1].force = -1.01 * two[0].force;
  const BreakageDecision d2 = analyse(model, two, paper, s);
  EXPECT_TRUE(d2.analysed);
  EXPECT_EQ(s.load_case.constraints.size(), 3u);
  EXPECT_NEAR(d2.load_sum.y, 0.0, 1e-9 * 20e3);
  // One contact in equilibrium support: the body's inertia balances it.
  BreakageParams eq;
  eq.support = Support::kEquilibrium;
  const BreakageDecision d1 = analyse(model, std::span(part.contacts).first(1), eq, s);
  EXPECT_TRUE(d1.analysed);
  EXPECT_NEAR(d1.load_sum.y, 0.0, 1e-9 * 20e3);
  // Zero forces: nothing to analyse.
  std::vector<ContactLoad> zero = part.contacts;
  for (auto& c : zero) c.force = {};
  EXPECT_FALSE(analyse(model, zero, eq, s).analysed);
}

TEST(Analyse, ResultsIndependentOfThreadCount) {
  const Particle base(20e3);
  const fem::BodyModel model(base.poly, {});
  const int n = 64;
  auto run = [&](int threads) {
    std::vector<double> out(n);
#pragma omp parallel num_threads(threads)
    {
      Scratch s;
#pragma omp for schedule(dynamic)
      for (int i = 0; i < n; ++i) {
        Particle p(5e3 + 500.0 * i);
        BreakageParams params;
        params.support = i % 3 == 0   ? Support::kPaper
                         : i % 3 == 1 ? Support::kPaperRoller
                                      : Support::kEquilibrium;
        const BreakageDecision d = analyse(model, p.contacts, params, s);
        out[i] = d.rat + d.first.sf + (d.line ? d.line->b : 0.0);
      }
    }
    return out;
  };
  const auto one = run(1), four = run(4);
  for (int i = 0; i < n; ++i) EXPECT_EQ(one[i], four[i]) << i;
}

TEST(Decide, VectorisedSafetyEqualsReference) {
  // decide() evaluates the elements with a branch-free loop; it must give exactly safety()'s results,
  // including weak elements, the thin band above sigma_t, pure tension and unstressed elements.
  fem::BodyModelOptions o;
  o.mesh.zones.push_back({rectangle(0.004, 0.02, {0.002, 0.0}), 0.3});
  const fem::BodyModel model(rectangle(0.01, 0.01), o);
  Scratch s;
  Rng rng(11);
  const int ne = model.n_elements();
  s.ws.sxx.resize(ne);
  s.ws.syy.resize(ne);
  s.ws.sxy.resize(ne);
  s.ws.gb.assign(2 * model.n_boundary(), 0.0);
  for (int e = 0; e < ne; ++e) {
    const int kind = e % 5;
    const double scale = kind == 0 ? 0.0 : kind == 1 ? 1e6 : kind == 2 ? 2e7 : kind == 3 ? 3e8 : 1.2e7;
    s.ws.sxx[e] = scale * rng.uniform(-1, 1);
    s.ws.syy[e] = kind == 4 ? 11.99e6 : scale * rng.uniform(-1, 1);
    s.ws.sxy[e] = kind == 4 ? 0.0 : scale * rng.uniform(-1, 1);
  }
  BreakageParams params;
  const BreakageDecision d = decide(model, params, s);
  int plastic = 0;
  for (int e = 0; e < ne; ++e) {
    HoekBrown hb = params.rock;
    hb.sigma_c *= model.strength_factors()[e];
    const fem::Principal p = fem::principal_compression_positive(s.ws.sxx[e], s.ws.syy[e], s.ws.sxy[e]);
    const ElementSafety ref = safety(hb, p.sigma1, p.sigma3);
    EXPECT_EQ(s.elements.mode[e], ref.mode) << e;
    if (std::isinf(ref.sf)) {
      EXPECT_TRUE(std::isinf(s.elements.sf[e])) << e;
    } else {
      EXPECT_NEAR(s.elements.sf[e], ref.sf, 1e-12 * ref.sf) << e;
    }
    if (ref.sf < 1.0) ++plastic;
  }
  EXPECT_EQ(d.n_plastic, plastic);
  EXPECT_GT(plastic, 0);
}

TEST(Decide, OnePlasticElementGivesTheLineAlongItsFailureDirection) {
  // Only element 7 is stressed: 24 MPa tension along x (internal tension positive). Compression positive
  // that is sigma3 = -24 MPa along x, sigma1 = 0 along y: tensile failure (SF 0.5), crack along sigma1, so
  // the line is the vertical through its centroid, written as an X-form x = 0 y + x_c.
  const fem::BodyModel model(rectangle(0.01, 0.01), {});
  Scratch s;
  const int ne = model.n_elements();
  s.ws.sxx.assign(ne, 0.0);
  s.ws.syy.assign(ne, 0.0);
  s.ws.sxy.assign(ne, 0.0);
  s.ws.gb.assign(2 * model.n_boundary(), 0.0);
  s.ws.sxx[7] = 24e6;
  const BreakageDecision d = decide(model, BreakageParams{}, s);
  ASSERT_EQ(d.n_plastic, 1);
  EXPECT_EQ(d.first.element, 7);
  EXPECT_EQ(d.first.mode, FailureMode::kTensile);
  EXPECT_NEAR(d.first.sf, 0.5, 1e-12);
  EXPECT_EQ(d.line_source, LineSource::kSingleElement);
  ASSERT_TRUE(d.line);
  EXPECT_EQ(d.line->kind, FitKind::kX);
  EXPECT_NEAR(d.line->m, 0.0, 1e-12);
  EXPECT_NEAR(d.line->b, model.centroids()[7].x, 1e-15);
  EXPECT_GT(d.n_crossed, 0);
  EXPECT_NEAR(d.ind, 1.0 / d.n_crossed, 1e-15);
  EXPECT_NEAR(d.rat, 1.0 / ne, 1e-15);
  EXPECT_FALSE(d.breaks);  // Rat = 1/n < 0.4
}

TEST(Decide, RatAndIndByCountAndByAreaFromTheElements) {
  // Rat and Ind recomputed here from decide()'s own element states and line, with crosses() per element:
  // by count (the default) and by area. The two routes share nothing but the stresses.
  const fem::BodyModel model(rectangle(0.01, 0.006), {});
  Scratch s;
  const int ne = model.n_elements();
  Rng rng(5);
  s.ws.sxx.resize(ne);
  s.ws.syy.resize(ne);
  s.ws.sxy.resize(ne);
  s.ws.gb.assign(2 * model.n_boundary(), 0.0);
  for (int e = 0; e < ne; ++e) {
    // A tensile band across the middle (x near 0) and random moderate stresses elsewhere.
    const bool band = std::abs(model.centroids()[e].x) < 0.0012;
    s.ws.sxx[e] = band ? 20e6 : 4e6 * rng.uniform(-1, 1);
    s.ws.syy[e] = 4e6 * rng.uniform(-1, 1);
    s.ws.sxy[e] = 2e6 * rng.uniform(-1, 1);
  }
  for (const bool by_area : {false, true}) {
    BreakageParams params;
    params.count_by_area = by_area;
    params.rat_f = 0.05;
    const BreakageDecision d = decide(model, params, s);
    ASSERT_TRUE(d.line);
    int plastic = 0, crossed = 0;
    double plastic_area = 0.0, crossed_area = 0.0;
    for (int e = 0; e < ne; ++e) {
      if (s.elements.sf[e] < 1.0) ++plastic, plastic_area += model.areas()[e];
      if (crosses(model, e, *d.line)) ++crossed, crossed_area += model.areas()[e];
    }
    ASSERT_GT(plastic, 3) << by_area;
    EXPECT_EQ(d.n_plastic, plastic) << by_area;
    EXPECT_EQ(d.n_crossed, crossed) << by_area;
    const double rat = by_area ? plastic_area / model.area() : static_cast<double>(plastic) / ne;
    const double ind = by_area ? plastic_area / crossed_area : static_cast<double>(plastic) / crossed;
    EXPECT_NEAR(d.rat, rat, 1e-12 * rat) << by_area;
    EXPECT_NEAR(d.ind, ind, 1e-12 * ind) << by_area;
  }
}

// A contact's patch is the arc between its crossing points whose middle is nearer the overlap centroid
// (ties: the counter-clockwise one from zone_a). build_load_case must follow this rule as evaluated here
// on Boundary::point, bit for bit, for centroids all over the body and for near-ties down to round-off:
// the guard for any faster way of deciding it (the patch hints are one, screen/patch_hint.hpp).
TEST(Analyse, ContactPatchIsTheArcWhoseMiddleIsNearerTheCentroid) {
  const fem::BodyModel model = particle_model();
  const double p = model.boundary().perimeter();
  BreakageParams params;
  params.support = Support::kEquilibrium;
  Scratch scratch;
  Rng rng(2026);
  int near_ties = 0, second_arc = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double sa = rng.uniform(0.0, p), sb = sa + rng.uniform(0.02, 0.98) * p;
    const Vec2 za = model.boundary().point(sa), zb = model.boundary().point(sb);
    const double a = model.boundary().arc_position(za), b = model.boundary().arc_position(zb);
    const double forward = fem::fmod_positive(b - a + p, p);
    const Vec2 m_ab = model.boundary().point(a + 0.5 * forward),
               m_ba = model.boundary().point(b + 0.5 * (p - forward));
    Vec2 x{rng.uniform(-0.008, 0.008), rng.uniform(-0.007, 0.007)};
    // Every other trial: on the bisector of the two middles, then off it by 1e-20 to 1e-2 of their
    // distance.
    if (trial % 2 == 1) {
      const Vec2 d = m_ba - m_ab;
      const double off = (trial % 4 == 1 ? 1.0 : -1.0) * 0.01 * std::pow(10.0, -rng.uniform(0.0, 18.0));
      x = 0.5 * (m_ab + m_ba) + off * d + rng.uniform(-0.5, 0.5) * perp(d);
      near_ties += std::abs(off) < 1e-12 ? 1 : 0;
    }
    const bool first = length_squared(m_ab - x) <= length_squared(m_ba - x);
    second_arc += first ? 0 : 1;
    fem::LoadCase want;
    const int w = first ? model.boundary().add_arc_patch(want, a, a + forward)
                        : model.boundary().add_arc_patch(want, b, b + (p - forward));
    const std::vector<ContactLoad> contacts{{x, {0.0, 1.0}, za, zb}};
    ASSERT_TRUE(build_load_case(model, contacts, params, scratch));
    const fem::LoadCase& got = scratch.load_case;
    const fem::Patch& pg = got.patches[got.loads[0].patch];
    const fem::Patch& pw = want.patches[w];
    ASSERT_EQ(pg.end - pg.begin, pw.end - pw.begin) << trial;
    for (int i = 0; i < pw.end - pw.begin; ++i) {
      EXPECT_EQ(got.entries[pg.begin + i].bnode, want.entries[pw.begin + i].bnode) << trial;
      EXPECT_EQ(got.entries[pg.begin + i].weight, want.entries[pw.begin + i].weight) << trial;
    }
  }
  EXPECT_GT(near_ties, 100);    // ties to within round-off occur
  EXPECT_GT(second_arc, 1000);  // and both arcs are chosen
}

// Paper support pins the two weakest contacts and loads the rest, in the order of a stable sort by force
// magnitude: checked against std::stable_sort for contact sets with many equal forces, small ones
// (ranked without branches) and large ones (more than 16 contacts: insertion sort).
TEST(Analyse, PaperOrdersContactsAsAStableSortByForce) {
  const Particle part(1.0);
  const fem::BodyModel model(part.poly, {});
  const double p = model.boundary().perimeter();
  BreakageParams params;
  Scratch scratch;
  Rng rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 20;
    std::vector<ContactLoad> contacts;
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) * p / n;
      const Vec2 a = model.boundary().point(s - 0.1 * p / n), b = model.boundary().point(s + 0.1 * p / n);
      // ties are common: four magnitudes, along the axes so that equal magnitudes square alike
      const double magnitude = 1.0 + std::floor(rng.uniform(0.0, 4.0));
      const Vec2 f = (i % 2 == 0 ? Vec2{magnitude, 0.0} : Vec2{0.0, -magnitude});
      contacts.push_back({0.5 * (a + b), f, a, b});
    }
    std::vector<int> want(n);
    for (int i = 0; i < n; ++i) want[i] = i;
    std::stable_sort(want.begin(), want.end(), [&](int x, int y) {
      return length_squared(contacts[x].force) < length_squared(contacts[y].force);
    });
    ASSERT_TRUE(build_load_case(model, contacts, params, scratch));
    const fem::LoadCase& lc = scratch.load_case;
    ASSERT_EQ(static_cast<int>(lc.loads.size()), n - 2) << trial;
    ASSERT_EQ(lc.constraints.size(), 4u);
    // the patches come in sorted order, pins first (two constraints each), then the loads: patch k is
    // the one nearest contact want[k] (the contacts are p / n apart along the outline)
    for (int k = 0; k < n; ++k) {
      int nearest = 0;
      for (int i = 1; i < n; ++i)
        if (length(lc.patches[k].mean - contacts[i].point) <
            length(lc.patches[k].mean - contacts[nearest].point))
          nearest = i;
      EXPECT_EQ(nearest, want[k]) << trial << " " << k;
      if (k >= 2) {
        EXPECT_EQ(lc.loads[k - 2].force, contacts[want[k]].force) << trial << " " << k;
      }
    }
    EXPECT_EQ(lc.constraints[0].patch, 0);
    EXPECT_EQ(lc.constraints[2].patch, 1);
  }
}
