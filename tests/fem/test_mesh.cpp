// Mesh quality, element count, weak zones and the boundary loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "fem/mesh.hpp"
#include "geometry/intersection.hpp"
#include "geometry/polygon.hpp"

using namespace talus;
using namespace talus::fem;

namespace {
double mesh_area(const Mesh& m) {
  double a = 0.0;
  for (const auto& t : m.elements)
    a += 0.5 * cross(m.nodes[t[1]] - m.nodes[t[0]], m.nodes[t[2]] - m.nodes[t[0]]);
  return a;
}
}  // namespace

TEST(Mesh, TargetCountAreaAndQuality) {
  const Polygon body{{0.0, 0.0}, {0.03, -0.004}, {0.041, 0.015}, {0.02, 0.03}, {-0.005, 0.018}};
  for (int target : {50, 200, 800}) {
    MeshOptions opt;
    opt.target_elements = target;
    const Mesh m = mesh_convex_polygon(body, opt);
    const double n = static_cast<double>(m.elements.size());
    EXPECT_NEAR(n / target, 1.0, 0.2) << target;
    EXPECT_NEAR(mesh_area(m), area(body), 1e-12 * area(body));
    for (const auto& t : m.elements)  // counter-clockwise, non-degenerate
      EXPECT_GT(cross(m.nodes[t[1]] - m.nodes[t[0]], m.nodes[t[2]] - m.nodes[t[0]]), 0.0);
    // CGAL's shape bound 0.125 guarantees about 20.7 degrees away from small input angles.
    EXPECT_GT(min_angle(m), 20.0 * std::numbers::pi / 180.0);
  }
}

TEST(Mesh, BoundaryLoopIsTheOutline) {
  const Polygon body = rectangle(0.04, 0.01);
  MeshOptions opt;
  opt.target_elements = 300;
  const Mesh m = mesh_convex_polygon(body, opt);
  double perimeter = 0.0, signed2 = 0.0;
  const std::size_t nb = m.boundary.size();
  std::set<int> unique(m.boundary.begin(), m.boundary.end());
  EXPECT_EQ(unique.size(), nb);
  for (std::size_t k = 0; k < nb; ++k) {
    const Vec2 a = m.nodes[m.boundary[k]], b = m.nodes[m.boundary[(k + 1) % nb]];
    perimeter += length(b - a);
    signed2 += cross(a, b);
    // every boundary node lies on the rectangle's outline
    EXPECT_NEAR(std::min(0.02 - std::abs(a.x), 0.005 - std::abs(a.y)), 0.0, 1e-15);
  }
  EXPECT_NEAR(perimeter, 0.1, 1e-14);
  EXPECT_GT(signed2, 0.0);  // counter-clockwise
  EXPECT_EQ(m.nodes[m.boundary[0]], body[0]);
}

TEST(Mesh, WeakZoneIsAnElementSet) {
  const Polygon body = rectangle(0.04, 0.01);
  MeshOptions opt;
  opt.target_elements = 400;
  // A zone across the whole depth, overhanging the body above and below: clipped to it.
  opt.zones.push_back({rectangle(0.008, 0.02, {0.01, 0.0}), 0.2});
  const Mesh m = mesh_convex_polygon(body, opt);
  double zone_area = 0.0;
  for (std::size_t e = 0; e < m.elements.size(); ++e) {
    const auto& t = m.elements[e];
    const Vec2 c = (m.nodes[t[0]] + m.nodes[t[1]] + m.nodes[t[2]]) / 3.0;
    const bool inside = std::abs(c.x - 0.01) < 0.004;
    EXPECT_EQ(m.zone[e] == 0, inside);
    if (m.zone[e] == 0)
      zone_area += 0.5 * cross(m.nodes[t[1]] - m.nodes[t[0]], m.nodes[t[2]] - m.nodes[t[0]]);
  }
  // The zone outline is made of element edges, so the element set covers the zone exactly.
  EXPECT_NEAR(zone_area, 0.008 * 0.01, 1e-15);
}

// A zone that holds a body vertex: the clip reconstructs that vertex a few ulps off, and unless the
// outline snaps it the two points make an outline edge of 4e-19 m, on which CGAL's refinement stops with
// an assertion (Refine_edges.h, "n == zone.fh") in the builds that check them.
TEST(Mesh, ZoneOverABodyVertexMeshesCleanly) {
  const Polygon body{{0.0048885769219821195, 0.00083690685683220274},
                     {0.003066164950545043, 0.0031489510912164715},
                     {-0.0046229415215326211, 0.0015187312556769522},
                     {-0.0046952356411443371, -0.0013705154157782162},
                     {0.00057466530362812159, -0.0039600905147964089}};
  MeshOptions opt;
  opt.target_elements = 175;
  opt.zones.push_back({rectangle(0.003, 0.02, {0.0, 0.0}), 0.25});
  const Mesh m = mesh_convex_polygon(body, opt);
  EXPECT_NEAR(mesh_area(m), area(body), 1e-12 * area(body));
  const std::size_t nb = m.boundary.size();
  double shortest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < nb; ++k)
    shortest = std::min(shortest, length(m.nodes[m.boundary[(k + 1) % nb]] - m.nodes[m.boundary[k]]));
  EXPECT_GT(shortest, 1e-6);  // m: no sliver edge on the outline
  double zone_area = 0.0;
  for (std::size_t e = 0; e < m.elements.size(); ++e)
    if (m.zone[e] == 0) {
      const auto& t = m.elements[e];
      zone_area += 0.5 * cross(m.nodes[t[1]] - m.nodes[t[0]], m.nodes[t[2]] - m.nodes[t[0]]);
    }
  Overlap ov;
  ASSERT_TRUE(convex_overlap(rectangle(0.003, 0.02, {0.0, 0.0}), body, ov));
  EXPECT_NEAR(zone_area, ov.area, 1e-12 * area(body));
}

TEST(Mesh, Deterministic) {
  const Polygon body = regular_polygon(7, 0.01, {0.001, 0.002}, 0.3);
  MeshOptions opt;
  const Mesh a = mesh_convex_polygon(body, opt);
  const Mesh b = mesh_convex_polygon(body, opt);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) EXPECT_EQ(a.nodes[i], b.nodes[i]);
  EXPECT_EQ(a.elements, b.elements);
}

TEST(Mesh, RejectsNonConvex) {
  const Polygon dart{{0, 0}, {1, 0.5}, {0, 1}, {0.3, 0.5}};
  EXPECT_THROW(mesh_convex_polygon(dart, {}), std::invalid_argument);
}

TEST(Mesh, EdgesAreListedOnceWithTheirElements) {
  // Euler for a triangulated disc: V - E + F = 1. Each boundary segment is an edge with one element,
  // every other edge has two, and each element owns its three edges.
  const Polygon body{{0.0, 0.0}, {0.03, -0.004}, {0.041, 0.015}, {0.02, 0.03}, {-0.005, 0.018}};
  MeshOptions opt;
  opt.target_elements = 200;
  const Mesh m = mesh_convex_polygon(body, opt);
  const std::vector<MeshEdge> edges = mesh_edges(m);
  EXPECT_EQ(m.nodes.size() - edges.size() + m.elements.size(), 1U);
  std::set<std::pair<int, int>> boundary;
  const std::size_t nb = m.boundary.size();
  for (std::size_t k = 0; k < nb; ++k) {
    const int a = m.boundary[k], b = m.boundary[(k + 1) % nb];
    boundary.insert({std::min(a, b), std::max(a, b)});
  }
  std::vector<int> owned(m.elements.size(), 0);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const MeshEdge& e = edges[i];
    ASSERT_LT(e.a, e.b);
    if (i > 0) {
      EXPECT_TRUE(std::pair(edges[i - 1].a, edges[i - 1].b) < std::pair(e.a, e.b));
    }
    EXPECT_EQ(e.e1 < 0, boundary.count({e.a, e.b}) == 1);
    if (e.e1 >= 0) {
      EXPECT_LT(e.e0, e.e1);
    }
    for (const int el : {e.e0, e.e1}) {
      if (el < 0) continue;
      const auto& t = m.elements[el];
      EXPECT_TRUE((t[0] == e.a || t[1] == e.a || t[2] == e.a) && (t[0] == e.b || t[1] == e.b || t[2] == e.b));
      ++owned[el];
    }
  }
  for (const int n : owned) EXPECT_EQ(n, 3);
}
