// The measurements of a biaxial sample (analysis/sample.hpp) on hand-made samples whose answers are known
// by hand: the outline, solid area, void ratio and strains of a walled box and of a ring of kinematic
// particles, the outline of a membrane and the share of its contacts in the stresses, and the stress columns
// of the history row against the principal values of a tensor built from two contacts of known force and
// direction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/history_row.hpp"
#include "analysis/sample.hpp"
#include "dem/world.hpp"
#include "geometry/polygon.hpp"
#include "protocols/box.hpp"

using namespace talus;
using namespace talus::analysis;

namespace {

constexpr double kThickness = 0.01;
constexpr double kDensity = 2500.0;

void add(dem::Particles& p, const Polygon& shape) {
  dem::NewParticle n;
  n.shape_world = shape;
  n.id = static_cast<std::int64_t>(p.size_n());
  dem::append_particle(p, n, kDensity, kThickness);
}

// A square of side s centred at c, turned by `angle` (rad) about its centre.
Polygon square(double s, Vec2 c, double angle = 0.0) {
  return transformed(rectangle(s, s), std::cos(angle), std::sin(angle), c);
}

double value(const HistoryRow& r, Col c) {
  EXPECT_TRUE(r[c].has_value()) << kColumnNames[static_cast<int>(c)];
  return r[c].value_or(NAN);
}

}  // namespace

TEST(SampleWalls, OutlineSolidsVoidRatioAndStrainsByHand) {
  // A box [10, 34] x [-5, 11] mm around four separate particles: squares of 2 and 3 mm (the 3 mm one
  // turned by 0.3 rad, which does not change its area), a 2 x 5 mm rectangle and a 4 mm square.
  // Outline: W = 24 mm, H = 16 mm, A = 384 mm^2, centre (22, 3) mm. Solids 4 + 9 + 10 + 16 = 39 mm^2:
  // e = (384 - 39) / 39 = 345 / 39, v = 1 + e.
  dem::Particles p;
  add(p, square(2e-3, {0.014, 0.0}));
  add(p, square(3e-3, {0.020, 0.004}, 0.3));
  add(p, rectangle(2e-3, 5e-3, {0.026, 0.001}));
  add(p, square(4e-3, {0.030, 0.006}));
  dem::World w(dem::DemParams{}, std::move(p), protocols::make_box_walls(0.010, 0.034, -0.005, 0.011));

  const SampleOutline o = sample_outline(w);
  EXPECT_FALSE(o.ring);
  EXPECT_NEAR(o.width, 24e-3, 1e-15);
  EXPECT_NEAR(o.height, 16e-3, 1e-15);
  EXPECT_NEAR(o.area, 384e-6, 1e-18);
  EXPECT_NEAR(o.centre.x, 22e-3, 1e-15);
  EXPECT_NEAR(o.centre.y, 3e-3, 1e-15);
  EXPECT_NEAR(solids_area(w, o), 39e-6, 1e-18);

  // Strains from a reference state W0 = 16, H0 = 11 mm, A0 = 176 mm^2 (the sample has since shortened by
  // 1 mm in y, widened by 8 mm and grown in area): axial (H0 - H) / H0 = -5 / 11 (it grew: H = 16),
  // lateral (W0 - W) / W0 = (16 - 24) / 16 = -0.5 (widening is negative), volumetric (A - A0) / A0 =
  // (384 - 176) / 176 = 208 / 176 (dilation positive).
  const SampleReference ref{16e-3, 11e-3, 176e-6};
  HistoryRow row;
  add_sample_columns(w, o, &ref, row);
  const double e = 345.0 / 39.0;
  EXPECT_NEAR(value(row, Col::kVoidRatio), e, 1e-12);
  EXPECT_NEAR(value(row, Col::kSpecificVolume), 1.0 + e, 1e-12);
  EXPECT_NEAR(value(row, Col::kAxialStrain), -5.0 / 11.0, 1e-12);
  EXPECT_NEAR(value(row, Col::kLateralStrain), -0.5, 1e-12);
  EXPECT_NEAR(value(row, Col::kVolumetricStrain), 208.0 / 176.0, 1e-12);
  // No contacts yet: every stress is zero (and sin phi 0, not 0 / 0).
  for (Col c : {Col::kSxx, Col::kSyy, Col::kSxy, Col::kSigma1, Col::kSigma3, Col::kP, Col::kQ, Col::kP2d,
                Col::kSinPhi, Col::kSxxBoundary, Col::kSyyBoundary}) {
    EXPECT_EQ(value(row, c), 0.0) << kColumnNames[static_cast<int>(c)];
  }

  // A sample that shortened and narrowed: reference W0 = 25, H0 = 20 mm, A0 = 500 mm^2: axial
  // 4 / 20 = 0.2, lateral 1 / 25 = 0.04, volumetric (384 - 500) / 500 = -0.232 (compaction negative).
  const SampleReference shortened{25e-3, 20e-3, 500e-6};
  HistoryRow row2;
  add_sample_columns(w, o, &shortened, row2);
  EXPECT_NEAR(value(row2, Col::kAxialStrain), 0.2, 1e-12);
  EXPECT_NEAR(value(row2, Col::kLateralStrain), 0.04, 1e-12);
  EXPECT_NEAR(value(row2, Col::kVolumetricStrain), -0.232, 1e-12);

  // Without a reference the strain columns stay empty.
  HistoryRow bare;
  add_sample_columns(w, o, nullptr, bare);
  EXPECT_FALSE(bare[Col::kAxialStrain].has_value());
  EXPECT_FALSE(bare[Col::kLateralStrain].has_value());
  EXPECT_FALSE(bare[Col::kVolumetricStrain].has_value());
  EXPECT_NEAR(value(bare, Col::kVoidRatio), e, 1e-12);
}

TEST(SampleRing, HullOfTheRingCentroidsAndTheSolidsInsideIt) {
  // Squares of side s = 1.5 mm on a 2 mm grid of 5 columns (x = 0, 2, .., 8 mm) and 4 rows (y = 0, 2, 4,
  // 6 mm) from an origin O = (10, 20) mm. The outer cells are the ring (14 kinematic squares: 4 corners
  // and 10 edge squares), the 3 x 2 inner cells are free squares. A free 6.4 x 0.4 mm sliver lies along
  // y = 3 mm between the inner rows (x from 0.8 to 7.2 mm: inside the hull, but its bounding circle of
  // radius 3.2 mm is not inside the hull's box, so it goes through the clipping path), and a free 1.5 mm
  // square lies outside the ring at x = 20 mm (ignored by the outline, no solid inside it).
  //
  // Hull of the ring centroids: the rectangle [0, 8] x [0, 6] mm through the centroids (the edge
  // centroids are collinear and dropped): W = 8, H = 6 mm, A = 48 mm^2, centre O + (4, 3) mm.
  // Solids inside it: each edge square half (1.125 mm^2), each corner square a quarter (0.5625 mm^2),
  // each inner square whole (2.25 mm^2), the sliver whole (2.56 mm^2), the outside square nothing:
  //   10 x 1.125 + 4 x 0.5625 + 6 x 2.25 + 2.56 = 11.25 + 2.25 + 13.5 + 2.56 = 29.56 mm^2.
  const Vec2 o0{0.010, 0.020};
  const double pitch = 2e-3;
  const double s = 1.5e-3;
  dem::Particles p;
  std::vector<std::uint32_t> ring;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 5; ++col) {
      const bool edge = row == 0 || row == 3 || col == 0 || col == 4;
      if (edge) ring.push_back(static_cast<std::uint32_t>(p.size_n()));
      add(p, square(s, o0 + Vec2{col * pitch, row * pitch}));
    }
  }
  ASSERT_EQ(ring.size(), 14U);
  add(p, rectangle(6.4e-3, 0.4e-3, o0 + Vec2{4e-3, 3e-3}));
  add(p, square(s, o0 + Vec2{20e-3, 3e-3}));
  for (const std::uint32_t i : ring) p.motion[i] = dem::Motion::kKinematic;
  dem::World w(dem::DemParams{}, std::move(p));

  const SampleOutline o = sample_outline(w);
  ASSERT_TRUE(o.ring);
  EXPECT_NEAR(o.width, 8e-3, 1e-15);
  EXPECT_NEAR(o.height, 6e-3, 1e-15);
  EXPECT_NEAR(o.area, 48e-6, 1e-17);
  EXPECT_NEAR(o.centre.x, o0.x + 4e-3, 1e-15);
  EXPECT_NEAR(o.centre.y, o0.y + 3e-3, 1e-15);
  const Polygon corners{o0, o0 + Vec2{8e-3, 0.0}, o0 + Vec2{8e-3, 6e-3}, o0 + Vec2{0.0, 6e-3}};
  ASSERT_EQ(o.hull.size(), 4U);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(o.hull[k].x, corners[k].x, 1e-15) << k;
    EXPECT_NEAR(o.hull[k].y, corners[k].y, 1e-15) << k;
  }
  const double solids = 29.56e-6;
  EXPECT_NEAR(solids_area(w, o), solids, 1e-9 * solids);

  // Void ratio and strains through the history columns: e = (48 - 29.56) / 29.56; reference W0 = 8.5,
  // H0 = 6.4 mm, A0 = 50 mm^2: axial 0.4 / 6.4 = 0.0625, lateral 0.5 / 8.5, volumetric -2 / 50 = -0.04.
  const SampleReference ref{8.5e-3, 6.4e-3, 50e-6};
  HistoryRow row;
  add_sample_columns(w, o, &ref, row);
  const double e = (48.0 - 29.56) / 29.56;
  EXPECT_NEAR(value(row, Col::kVoidRatio), e, 1e-9);
  EXPECT_NEAR(value(row, Col::kSpecificVolume), 1.0 + e, 1e-9);
  EXPECT_NEAR(value(row, Col::kAxialStrain), 0.0625, 1e-12);
  EXPECT_NEAR(value(row, Col::kLateralStrain), 0.5 / 8.5, 1e-12);
  EXPECT_NEAR(value(row, Col::kVolumetricStrain), -0.04, 1e-12);
}

TEST(SampleRing, CentreIsTheMiddleOfTheExtentNotTheHullCentroid) {
  // A three-particle "ring" of 1 mm squares with centroids A (0, 0), B (6, 0) and C (0, 3) mm: the hull
  // is that triangle (area 9 mm^2, centroid (2, 1) mm); the extent is 6 x 3 mm, its middle (3, 1.5) mm,
  // the centre sample.hpp names. Solids inside the hull (edge BC: y = 3 - x / 2):
  //   square at A: the quarter in the right angle, 0.25 mm^2;
  //   square at B: x in [5.5, 6], 0 <= y <= (6 - x) / 2: integral = 0.5^2 / 4 = 0.0625 mm^2;
  //   square at C: x in [0, 0.5], 2.5 <= y <= 3 - x / 2: integral of (0.5 - x / 2) = 0.1875 mm^2;
  //   a free square at (1.2, 0.7) mm, wholly inside: 1 mm^2.  Total 1.5 mm^2.
  dem::Particles p;
  add(p, square(1e-3, {0.0, 0.0}));
  add(p, square(1e-3, {0.0, 3e-3}));
  add(p, square(1e-3, {6e-3, 0.0}));
  add(p, square(1e-3, {1.2e-3, 0.7e-3}));
  for (std::uint32_t i = 0; i < 3; ++i) p.motion[i] = dem::Motion::kKinematic;
  dem::World w(dem::DemParams{}, std::move(p));
  const SampleOutline o = sample_outline(w);
  ASSERT_TRUE(o.ring);
  EXPECT_NEAR(o.width, 6e-3, 1e-15);
  EXPECT_NEAR(o.height, 3e-3, 1e-15);
  EXPECT_NEAR(o.area, 9e-6, 1e-18);
  EXPECT_NEAR(o.centre.x, 3e-3, 1e-15);
  EXPECT_NEAR(o.centre.y, 1.5e-3, 1e-15);
  ASSERT_EQ(o.hull.size(), 3U);
  EXPECT_NEAR(solids_area(w, o), 1.5e-6, 1e-9 * 1.5e-6);
}

TEST(SampleColumns, StressColumnsAreThePrincipalValuesOfTheTensor) {
  // Two contacts of known force and direction in a 20 x 10 mm walled box (the walls touch nothing):
  //   pair 1 along n = (cos 30, sin 30): a 2 mm and a 1.6 mm square, turned by 30 deg, face to face
  //     with delta1 = 10 um overlap: the overlap is a 1.6 mm x 10 um rectangle, depth 10 um, force
  //     kn delta1 = 200 N along n; branch length l1 = 1 + 0.8 mm - delta1 = 1.79 mm;
  //   pair 2 along m = (-sin 30, cos 30): a 2 mm and a 1.2 mm square with delta2 = 5 um: 100 N, l2 =
  //     1 + 0.6 mm - delta2 = 1.595 mm.
  // sigma = (F1 l1 n n + F2 l2 m m) / (A t): its principal values are F1 l1 / (A t) = 179 kPa and
  // F2 l2 / (A t) = 79.75 kPa, with A = 200 mm^2, t = 1 cm; sxx = s1 cos^2 + s3 sin^2, syy = s1 sin^2 +
  // s3 cos^2, sxy = (s1 - s3) sin cos. One step computes the contacts and then moves the particles apart
  // by (F / m) dt^2 = 4 c^2 delta m_min / m (dt = 2 c sqrt(m_min / kn)), before the branch vectors are
  // read: 2e-4 of l with the default c = 0.1, so the step is taken with c = 1e-3 (a 2e-8 change).
  const double th = std::numbers::pi / 6.0;
  const Vec2 n{std::cos(th), std::sin(th)};
  const Vec2 m{-std::sin(th), std::cos(th)};
  const double d1 = 10e-6;
  const double d2 = 5e-6;
  const Vec2 c1{0.005, 0.005};
  const Vec2 c2{0.015, 0.005};
  dem::Particles p;
  add(p, square(2e-3, c1, th));
  add(p, square(1.6e-3, c1 + (1.8e-3 - d1) * n, th));
  add(p, square(2e-3, c2, th));
  add(p, square(1.2e-3, c2 + (1.6e-3 - d2) * m, th));
  dem::DemParams params;
  params.contact.kn = 2e7;
  params.dt_safety = 1e-3;
  dem::World w(params, std::move(p), protocols::make_box_walls(0.0, 0.020, 0.0, 0.010));
  w.step();
  ASSERT_EQ(w.contacts().size(), 2U);
  ASSERT_TRUE(w.wall_contacts().empty());

  const SampleOutline o = sample_outline(w);
  HistoryRow row;
  add_sample_columns(w, o, nullptr, row);
  const double at = 200e-6 * kThickness;
  const double s1_hand = 200.0 * (1.8e-3 - d1) / at;
  const double s3_hand = 100.0 * (1.6e-3 - d2) / at;
  const double c2t = n.x * n.x;
  const double s2t = n.y * n.y;
  const double tol = 1e-6 * s1_hand;
  EXPECT_NEAR(value(row, Col::kSxx), s1_hand * c2t + s3_hand * s2t, tol);
  EXPECT_NEAR(value(row, Col::kSyy), s1_hand * s2t + s3_hand * c2t, tol);
  EXPECT_NEAR(value(row, Col::kSxy), (s1_hand - s3_hand) * n.x * n.y, tol);
  EXPECT_NEAR(value(row, Col::kSigma1), s1_hand, tol);
  EXPECT_NEAR(value(row, Col::kSigma3), s3_hand, tol);

  // The row is consistent in itself: sigma1 / sigma3 are the eigenvalues of [sxx sxy; sxy syy] of the
  // row (computed here), and p, q, p2d, sin phi follow from them as INTERFACE.md defines them.
  const double sxx = value(row, Col::kSxx);
  const double syy = value(row, Col::kSyy);
  const double sxy = value(row, Col::kSxy);
  const double mean = 0.5 * (sxx + syy);
  const double radius = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
  const double s1 = value(row, Col::kSigma1);
  const double s3 = value(row, Col::kSigma3);
  const double rel = 1e-12 * s1;
  EXPECT_NEAR(s1, mean + radius, rel);
  EXPECT_NEAR(s3, mean - radius, rel);
  // The eigen-equation itself: det([sxx - s, sxy; sxy, syy - s]) = 0 for both.
  for (double sig : {s1, s3}) EXPECT_NEAR((sxx - sig) * (syy - sig) - sxy * sxy, 0.0, 1e-10 * s1 * s1);
  EXPECT_GT(s1, s3);
  EXPECT_NEAR(value(row, Col::kP), (s1 + 2.0 * s3) / 3.0, rel);
  EXPECT_NEAR(value(row, Col::kQ), s1 - s3, rel);
  EXPECT_NEAR(value(row, Col::kP2d), 0.5 * (s1 + s3), rel);
  EXPECT_NEAR(value(row, Col::kSinPhi), (s1 - s3) / (s1 + s3), 1e-12);
  // Solids 4 + 2.56 + 4 + 1.44 = 12 mm^2 in 200 mm^2: e = 188 / 12, and v = 1 + e of the row.
  const double e = value(row, Col::kVoidRatio);
  EXPECT_NEAR(e, 188.0 / 12.0, 1e-12);
  EXPECT_NEAR(value(row, Col::kSpecificVolume), 1.0 + e, 1e-12);
  // The walls carry nothing.
  EXPECT_EQ(value(row, Col::kSxxBoundary), 0.0);
  EXPECT_EQ(value(row, Col::kSyyBoundary), 0.0);
}

TEST(SampleMembrane, OutlineIsTheNodePolygonAndItsContactsCountLikeWalls) {
  // A box [0, 20] x [0, 16] mm whose side walls give way to a membrane of 1 mm segments: the outline is
  // the polygon of its nodes closed by the platens, A = W H while it is straight, and W = A / H, the mean
  // width, once the right chain bulges. A 2 mm square pressed 10 um into the right side is held by the
  // membrane: its contact enters the Rothenburg stress as a wall contact would, with the branch from the
  // square's centroid to the contact point, and the boundary stress with the branch from the centre.
  const double w = 0.020, h = 0.016;
  dem::Particles p;
  add(p, square(2e-3, {w - 1e-3 + 1e-5, 0.008}));
  dem::DemParams d;
  d.thickness = kThickness;
  d.contact.wall_friction = 0.0;
  dem::World world(d, std::move(p), protocols::make_box_walls(0.0, w, 0.0, h));
  dem::MembraneLayout l;
  l.x_right = w;
  l.y_top = h;
  l.segment_length = 1e-3;
  l.node_mass = 1e-3;
  const int keep[] = {protocols::kBottom, protocols::kTop};
  world.set_boundary(keep, dem::make_membrane(l));
  ASSERT_EQ(world.walls().size(), 2U);

  SampleOutline o = sample_outline(world);
  ASSERT_TRUE(o.membrane);
  EXPECT_FALSE(o.ring);
  EXPECT_NEAR(o.height, h, 1e-15);
  EXPECT_NEAR(o.area, w * h, 1e-15);
  EXPECT_NEAR(o.width, w, 1e-15);
  EXPECT_NEAR(o.centre.x, 0.5 * w, 1e-15);
  EXPECT_NEAR(o.centre.y, 0.5 * h, 1e-15);
  EXPECT_NEAR(solids_area(world, o), 4e-6, 1e-18);

  world.step();
  ASSERT_EQ(world.contacts().size(), 0U);
  const auto& wc = world.wall_contacts();
  ASSERT_GE(wc.size(), 2U);  // the square spans two or more segments
  o = sample_outline(world);
  double rxx = 0.0, bxx = 0.0, fx = 0.0;
  for (const dem::WallContact& c : wc) {
    ASSERT_TRUE(dem::is_membrane_code(c.wall));
    rxx -= (c.geom.point.x - world.particles().position[0].x) * c.force.x;
    bxx -= (c.geom.point.x - o.centre.x) * c.force.x;
    fx += c.force.x;
  }
  EXPECT_LT(fx, 0.0);  // pushed back in
  const double at = o.area * kThickness;
  EXPECT_NEAR(sample_stress(world, o).stress.xx, rxx / at, 1e-12 * std::abs(rxx / at));
  EXPECT_NEAR(boundary_stress(world, o).xx, bxx / at, 1e-12 * std::abs(bxx / at));

  // Bulge the right chain by 2 mm in its middle (a triangle of 2 mm x 16 mm, 16 mm^2 more).
  dem::WorldRestart r = world.restart_data();
  dem::Membrane& m = *r.membrane;
  for (std::size_t j = 0; j < m.n_right; ++j) {
    const double s = m.position[j].y / h;
    m.position[j].x = w + 2e-3 * (1.0 - std::abs(2.0 * s - 1.0));
  }
  world.restore(r);
  o = sample_outline(world);
  EXPECT_NEAR(o.area, w * h + 16e-6, 1e-15);
  EXPECT_NEAR(o.width, (w * h + 16e-6) / h, 1e-15);
}
