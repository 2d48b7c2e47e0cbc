// Contact geometry and contact laws on hand-made overlaps.
#include <gtest/gtest.h>

#include "dem/contact.hpp"
#include "geometry/intersection.hpp"

using namespace talus;
using namespace talus::dem;

TEST(ContactGeometry, FaceToFaceSquaresGiveDepthAndNormal) {
  // Two unit squares overlapping by d = 0.01 along x: overlap 0.01 x 1, crossing points on the faces.
  const Polygon a = rectangle(1.0, 1.0, {0.0, 0.0});
  const Polygon b = rectangle(1.0, 1.0, {0.99, 0.0});
  Overlap ov;
  ASSERT_TRUE(convex_overlap(a, b, ov));
  const ContactGeometry g = make_contact_geometry(ov, {0.99, 0.0});
  EXPECT_NEAR(g.area, 0.01, 1e-15);
  EXPECT_NEAR(g.length, 1.0, 1e-12);
  EXPECT_NEAR(g.depth, 0.01, 1e-12);
  EXPECT_NEAR(g.normal.x, 1.0, 1e-12);
  EXPECT_NEAR(g.normal.y, 0.0, 1e-12);
  EXPECT_NEAR(g.point.x, 0.495, 1e-12);
  ContactParams p;
  p.kn = 1e6;
  EXPECT_NEAR(normal_force_depth(g, p), 1e4, 1e-6);
  p.area_ref_length = 0.5;
  EXPECT_NEAR(normal_force_area(g, p), 1e6 * 0.01 / 0.5, 1e-6);
}

TEST(ContactGeometry, NormalPointsFromIToJ) {
  const Polygon a = regular_polygon(6, 1.0, {0.0, 0.0}, 0.3);
  const Polygon b = regular_polygon(5, 1.0, {0.0, 1.8}, 0.1);
  Overlap ov;
  ASSERT_TRUE(convex_overlap(a, b, ov));
  const ContactGeometry g = make_contact_geometry(ov, {0.0, 1.8});
  EXPECT_GT(g.normal.y, 0.9);
  EXPECT_NEAR(length(g.normal), 1.0, 1e-14);
}

TEST(ContactGeometry, InsideFallsBackToBranch) {
  const Polygon a = rectangle(2.0, 2.0);
  const Polygon b = rectangle(0.2, 0.2, {0.3, 0.0});
  Overlap ov;
  ASSERT_TRUE(convex_overlap(a, b, ov));
  EXPECT_LT(ov.n_crossings, 2);
  const ContactGeometry g = make_contact_geometry(ov, {0.3, 0.0});
  EXPECT_NEAR(g.normal.x, 1.0, 1e-14);
  EXPECT_GT(g.depth, 0.0);
}

TEST(Tangential, SpringThenCoulombCap) {
  ContactParams p;
  p.ks = 1000.0;
  p.friction = 0.5;
  bool slipped = false;
  const Vec2 n{0.0, 1.0};  // tangent t = perp(n) = (-1, 0)
  // Relative velocity of j along +x for dt: du_t = (v . t) dt = -1e-4 m -> ft = +0.1 t... on j: -ks du_t t.
  Vec2 ft = tangential_force({}, n, {1.0, 0.0}, 1e-4, 10.0, p, &slipped);
  EXPECT_FALSE(slipped);
  EXPECT_NEAR(ft.x, -0.1, 1e-12);  // opposes the relative motion of j
  // Keep sliding: the force grows until mu Fn = 5 N and stays there.
  for (int k = 0; k < 100; ++k) ft = tangential_force(ft, n, {1.0, 0.0}, 1e-3, 10.0, p, &slipped);
  EXPECT_TRUE(slipped);
  EXPECT_NEAR(ft.x, -5.0, 1e-12);
  // The stored force follows a rotating contact plane with its magnitude kept.
  const Vec2 n2 = normalized(Vec2{0.1, 1.0});
  const Vec2 ft2 = tangential_force(ft, n2, {}, 1e-3, 10.0, p, &slipped);
  EXPECT_NEAR(length(ft2), 5.0, 1e-12);
  EXPECT_NEAR(dot(ft2, n2), 0.0, 1e-12);
}

TEST(NormalLaws, TableHasBothLaws) {
  EXPECT_EQ(normal_law_fn(NormalLaw::kDepth), &normal_force_depth);
  EXPECT_EQ(normal_law_fn(NormalLaw::kArea), &normal_force_area);
}
