// libFuzzer target: the polygon kernels of the DEM and the breakage (convex_overlap, halfplane_overlap,
// split_by_line) on two small convex polygons and a line decoded from the bytes. The polygons are convex
// hulls of decoded points (coarse grids, which give collinear and repeated points, fine grids, or points
// of an ellipse), at a decoded scale and distance from the origin; the second is independent, a rotated
// copy or a translated copy of the first (aligned faces, shared boundary stretches). Invariants:
//  - overlap: area positive and at most the smaller polygon's, the same with the polygons swapped (the
//    other clip order), its polygon convex and inside both, its centroid inside both, an even number of
//    crossings lying on both boundaries, and no crossing only when one polygon holds the other; a
//    separating edge (geometry/separation.hpp) reported only for a pair without overlap either way round;
//  - half-plane: the parts on the two sides of a line add up to the polygon, each on its side;
//  - split: the parts are convex, on their sides of the line, share the cut points, and their areas sum
//    to the parent's within a relative 1e-9; a line through the interior always splits.
// Tolerances are relative 1e-9 plus a round-off floor proportional to the distance from the origin (the
// kernels subtract coordinates of that size). A violation prints the input geometry and aborts, which
// libFuzzer reports as a crash with the input saved.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "geometry/hull.hpp"
#include "geometry/intersection.hpp"
#include "geometry/polygon.hpp"
#include "geometry/separation.hpp"
#include "geometry/split.hpp"

namespace {

using talus::Polygon;
using talus::Vec2;

struct Case {
  Polygon a;
  Polygon b;
  Vec2 point;
  Vec2 dir;
};

const Case* g_case = nullptr;  // for the report of a violation

void print_polygon(const char* name, const Polygon& p) {
  std::fprintf(stderr, "%s = [", name);
  for (Vec2 v : p) std::fprintf(stderr, "[%.17g, %.17g], ", v.x, v.y);
  std::fprintf(stderr, "]\n");
}

void require(bool ok, const char* what, double got = 0.0, double limit = 0.0) {
  if (ok) return;
  std::fprintf(stderr, "polygon kernel invariant violated: %s (%.17g vs %.17g)\n", what, got, limit);
  if (g_case) {
    print_polygon("a", g_case->a);
    print_polygon("b", g_case->b);
    std::fprintf(stderr, "line point = [%.17g, %.17g], direction = [%.17g, %.17g]\n", g_case->point.x,
                 g_case->point.y, g_case->dir.x, g_case->dir.y);
  }
  std::abort();
}

double perimeter(const Polygon& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += talus::length(p[(i + 1) % p.size()] - p[i]);
  return s;
}

double extent(const Polygon& p) {
  const talus::Aabb box = talus::bounding_box(p);
  return talus::length(box.hi - box.lo);
}

// Largest coordinate magnitude: the size of the round-off of a difference of coordinates.
double magnitude(const Polygon& p) {
  double r = 0.0;
  for (Vec2 v : p) r = std::max({r, std::abs(v.x), std::abs(v.y)});
  return r;
}

// Round-off allowance on an area computed from vertices of size R with boundary length P.
double area_tol(double area, double r, double p) {
  return 1e-9 * area + 64.0 * DBL_EPSILON * r * p;
}

// Signed distance of x from the line of edge a->b, positive on its left.
double side(Vec2 a, Vec2 b, Vec2 x) {
  return talus::cross(b - a, x - a) / talus::length(b - a);
}

// Allowance on the distance of a point from the line of an edge of length e in a polygon of size L: the
// edge's direction is off by about eps R / e, which moves a point at distance L by L eps R / e.
double distance_tol(double r, double l, double e) {
  return 64.0 * DBL_EPSILON * r * (1.0 + l / e) + 1e-9 * l;
}

// x lies in the convex ccw polygon p (within round-off).
bool inside(const Polygon& p, Vec2 x, double r) {
  const double l = extent(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % p.size()];
    const double e = talus::length(b - a);
    if (e > 0.0 && side(a, b, x) < -distance_tol(r, l, e)) return false;
  }
  return true;
}

// Convex and counter-clockwise (within round-off): positive area and every vertex on the left of every
// edge's line. The second also refuses outlines that wind more than once.
bool convex_ccw(const Polygon& p, double r) {
  if (p.size() < 3 || !(talus::signed_area(p) > 0.0)) return false;
  for (Vec2 v : p) {
    if (!inside(p, v, r)) return false;
  }
  return true;
}

double distance_to_boundary(const Polygon& p, Vec2 x) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], e = p[(i + 1) % p.size()] - a;
    const double l2 = talus::length_squared(e);
    const double t = l2 > 0.0 ? std::clamp(talus::dot(x - a, e) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, talus::length(a + t * e - x));
  }
  return best;
}

// Points whose hull is one of the polygons: in units of `s` about `o`.
Polygon decode_polygon(FuzzedDataProvider& in, double s, Vec2 o) {
  const int kind = in.ConsumeIntegralInRange<int>(0, 2);
  const int n = in.ConsumeIntegralInRange<int>(3, 16);
  std::vector<Vec2> pts;
  if (kind == 2) {
    const double rx = 0.5 + in.ConsumeIntegral<std::uint8_t>() / 255.0;
    const double ry = 0.5 + in.ConsumeIntegral<std::uint8_t>() / 255.0;
    const double phi = in.ConsumeIntegral<std::uint16_t>() * (2.0 * std::numbers::pi / 65536.0);
    for (int i = 0; i < n; ++i) {
      const double th = in.ConsumeIntegral<std::uint16_t>() * (2.0 * std::numbers::pi / 65536.0);
      const Vec2 q = talus::rotate({rx * std::cos(th), ry * std::sin(th)}, std::cos(phi), std::sin(phi));
      pts.push_back(o + s * q);
    }
  } else {
    // A coarse grid (9 x 9) or a fine one.
    const double unit = kind == 0 ? 0.125 : 1.0 / 32768.0;
    for (int i = 0; i < n; ++i) {
      const double x = kind == 0 ? in.ConsumeIntegralInRange<int>(-8, 8) : in.ConsumeIntegral<std::int16_t>();
      const double y = kind == 0 ? in.ConsumeIntegralInRange<int>(-8, 8) : in.ConsumeIntegral<std::int16_t>();
      pts.push_back(o + s * unit * Vec2{x, y});
    }
  }
  return talus::convex_hull(pts);
}

Case decode(FuzzedDataProvider& in) {
  Case c;
  // Particle sizes from 1e-12 to 1e6 m, up to 2048 sizes from the origin.
  const double s = std::ldexp(1.0, in.ConsumeIntegralInRange<int>(-40, 20));
  const Vec2 o =
      16.0 * s * Vec2{double(in.ConsumeIntegral<std::int8_t>()), double(in.ConsumeIntegral<std::int8_t>())};
  c.a = decode_polygon(in, s, o);
  const int relation = in.ConsumeIntegralInRange<int>(0, 2);
  const Vec2 shift =
      s / 64.0 * Vec2{double(in.ConsumeIntegral<std::int8_t>()), double(in.ConsumeIntegral<std::int8_t>())};
  if (relation == 0 || c.a.size() < 3) {
    c.b = decode_polygon(in, s, o + shift);
  } else if (relation == 1) {
    const double th = in.ConsumeIntegral<std::uint16_t>() * (2.0 * std::numbers::pi / 65536.0);
    Polygon local;
    for (Vec2 v : c.a) local.push_back(v - o);
    c.b = talus::transformed(local, std::cos(th), std::sin(th), o + shift);
  } else {
    // A translated copy: every edge parallel to one of a's, so faces can lie flush.
    for (Vec2 v : c.a) c.b.push_back(v + shift);
  }
  if (in.ConsumeBool() && !c.a.empty()) {
    c.point = c.a[in.ConsumeIntegralInRange<std::size_t>(0, c.a.size() - 1)];  // through a vertex
  } else {
    c.point =
        o +
        s / 64.0 * Vec2{double(in.ConsumeIntegral<std::int8_t>()), double(in.ConsumeIntegral<std::int8_t>())};
  }
  if (in.ConsumeBool()) {
    c.dir = {double(in.ConsumeIntegral<std::int8_t>()), double(in.ConsumeIntegral<std::int8_t>())};
  } else {
    const double th = in.ConsumeIntegral<std::uint16_t>() * (2.0 * std::numbers::pi / 65536.0);
    c.dir = {std::cos(th), std::sin(th)};
  }
  return c;
}

void check_overlap(const Polygon& a, const Polygon& b, double r) {
  talus::Overlap ab, ba;
  Polygon pab;
  const bool hit_ab = talus::convex_overlap(a, b, ab, &pab);
  const bool hit_ba = talus::convex_overlap(b, a, ba);
  const double area_a = talus::area(a), area_b = talus::area(b);
  const double smaller = std::min(area_a, area_b);
  const double tol = area_tol(smaller, r, perimeter(a) + perimeter(b));
  const double got_ab = hit_ab ? ab.area : 0.0, got_ba = hit_ba ? ba.area : 0.0;
  require(std::abs(got_ab - got_ba) <= tol, "overlap area the same both ways round", got_ab, got_ba);
  // A separating edge (the DEM's shortcut for pairs apart) is reported only where there is no overlap.
  const int sep = talus::find_separating_edge(a, b);
  if (sep != talus::kNoSeparation) {
    require(!hit_ab && !hit_ba, "no overlap where a separating edge is reported", got_ab, 0.0);
    require(talus::separated_by(a, b, sep), "the reported separating edge separates");
  }
  if (!hit_ab) return;
  require(ab.area > 0.0, "a reported overlap has positive area", ab.area, 0.0);
  require(ab.area <= smaller + tol, "overlap area at most the smaller area", ab.area, smaller);
  require(std::abs(talus::area(pab) - ab.area) <= tol, "overlap polygon has the reported area",
          talus::area(pab), ab.area);
  require(convex_ccw(pab, r), "overlap polygon convex and counter-clockwise");
  for (Vec2 v : pab) require(inside(a, v, r) && inside(b, v, r), "overlap vertices inside both polygons");
  require(inside(a, ab.centroid, r) && inside(b, ab.centroid, r), "overlap centroid inside both polygons");
  require(ab.n_crossings % 2 == 0, "an even number of crossings", ab.n_crossings, 0);
  const double on = 64.0 * DBL_EPSILON * r + 1e-9 * std::max(extent(a), extent(b));
  if (ab.n_crossings >= 2) {
    for (Vec2 p : {ab.p1, ab.p2}) {
      require(distance_to_boundary(a, p) <= on, "crossing point on a's boundary", distance_to_boundary(a, p),
              on);
      require(distance_to_boundary(b, p) <= on, "crossing point on b's boundary", distance_to_boundary(b, p),
              on);
    }
  } else {
    require(std::abs(ab.area - area_a) <= tol || std::abs(ab.area - area_b) <= tol,
            "no crossing only when one polygon holds the other", ab.area, smaller);
  }
}

void check_halfplane(const Polygon& a, Vec2 point, Vec2 normal, double r) {
  const double area_a = talus::area(a);
  const double tol = area_tol(area_a, r, 2.0 * perimeter(a));
  double sum = 0.0;
  for (const Vec2 n : {normal, -normal}) {
    talus::Overlap o;
    Polygon part;
    if (!talus::halfplane_overlap(a, point, n, o, &part)) continue;
    require(o.area <= area_a + tol, "half-plane part at most the polygon", o.area, area_a);
    require(convex_ccw(part, r), "half-plane part convex and counter-clockwise");
    const double l = extent(a);
    for (Vec2 v : part) {
      require(talus::dot(n, v - point) <= distance_tol(r, l, l), "half-plane part behind its line",
              talus::dot(n, v - point), 0.0);
    }
    sum += o.area;
  }
  require(std::abs(sum - area_a) <= tol, "the two half-plane parts add up to the polygon", sum, area_a);
}

void check_split(const Polygon& a, Vec2 point, Vec2 direction, double r) {
  const Vec2 dir = talus::normalized(direction);
  const double l = extent(a);
  const double line_tol = distance_tol(r, l, l);
  const std::optional<talus::SplitResult> s = talus::split_by_line(a, point, direction);
  if (!s) {
    // Refused: the line must miss the interior, i.e. leave (almost) every vertex on one side.
    double lo = 0.0, hi = 0.0;
    for (Vec2 v : a) {
      lo = std::min(lo, talus::cross(dir, v - point));
      hi = std::max(hi, talus::cross(dir, v - point));
    }
    const double clear = 1e-6 * l + line_tol;
    require(!(lo < -clear && hi > clear), "a line through the interior splits the polygon", std::min(-lo, hi),
            clear);
    return;
  }
  const double area_a = talus::area(a);
  const double sum = talus::signed_area(s->left) + talus::signed_area(s->right);
  require(std::abs(sum - area_a) <= area_tol(area_a, r, 2.0 * perimeter(a)),
          "split areas add up to the parent's", sum, area_a);
  require(convex_ccw(s->left, r) && convex_ccw(s->right, r), "split parts convex and counter-clockwise");
  for (Vec2 v : s->left) require(talus::cross(dir, v - point) >= -line_tol, "left part on the left", 0, 0);
  for (Vec2 v : s->right) require(talus::cross(dir, v - point) <= line_tol, "right part on the right", 0, 0);
  for (Vec2 c : {s->cut_a, s->cut_b}) {
    require(std::abs(talus::cross(dir, c - point)) <= line_tol, "cut points on the line",
            talus::cross(dir, c - point), line_tol);
    require(distance_to_boundary(a, c) <= line_tol, "cut points on the outline", distance_to_boundary(a, c),
            line_tol);
    const auto has = [c](const Polygon& p) { return std::find(p.begin(), p.end(), c) != p.end(); };
    require(has(s->left) && has(s->right), "both parts share the cut points");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const Case c = decode(in);
  g_case = &c;
  const double r = std::max({magnitude(c.a), magnitude(c.b), std::abs(c.point.x), std::abs(c.point.y)});
  const bool a_ok = c.a.size() >= 3, b_ok = c.b.size() >= 3;
  // Degenerate hulls (fewer than 3 points) still go through the kernels, for the sanitizers.
  if (a_ok && b_ok) {
    check_overlap(c.a, c.b, r);
    check_overlap(c.a, c.a, r);
  } else {
    talus::Overlap o;
    (void)talus::convex_overlap(c.a, c.b, o);
  }
  const Vec2 normal = talus::normalized(talus::perp(c.dir));
  if (a_ok && talus::length_squared(normal) > 0.0) {
    check_halfplane(c.a, c.point, normal, r);
    check_split(c.a, c.point, c.dir, r);
  } else {
    talus::Overlap o;
    (void)talus::halfplane_overlap(c.a, c.point, normal, o);
    (void)talus::split_by_line(c.a, c.point, c.dir);
  }
  g_case = nullptr;
  return 0;
}
