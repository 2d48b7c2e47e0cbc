#include "geometry/intersection.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace talus {
namespace {

// A vertex of the polygon being clipped, with what we know of it:
// on_b: it lies on the clipping polygon's boundary (it was created on, or found on, a clip line);
// edge_on_a: the edge from this vertex to the next one is part of polygon a's boundary.
struct ClipVertex {
  Vec2 p;
  bool on_b;
  bool edge_on_a;
};

using ClipBuffer = std::vector<ClipVertex>;

// Clips `in` by the half-plane side(x) >= 0 with side(x) = cross(e, x - o) (left of o + s e).
void clip_by_line(const ClipBuffer& in, Vec2 o, Vec2 e, ClipBuffer& out) {
  out.clear();
  const std::size_t n = in.size();
  if (n == 0) return;
  double d_prev = cross(e, in[n - 1].p - o);
  for (std::size_t i = 0; i < n; ++i) {
    const ClipVertex& prev = in[(i + n - 1) % n];
    const ClipVertex& cur = in[i];
    const double d_cur = cross(e, cur.p - o);
    const bool prev_in = d_prev >= 0.0;
    const bool cur_in = d_cur >= 0.0;
    if (prev_in != cur_in) {
      // The edge prev -> cur crosses the line: the crossing point lies on b's boundary, and the piece
      // of the edge that is kept keeps the edge's a-membership.
      const double t = d_prev / (d_prev - d_cur);
      const Vec2 x = prev.p + t * (cur.p - prev.p);
      // Entering (prev out, cur in): the edge x -> cur is part of prev -> cur.
      // Leaving (prev in, cur out): the next output edge runs along the clip line, not along a.
      out.push_back({x, true, cur_in ? prev.edge_on_a : false});
    }
    if (cur_in) {
      ClipVertex kept = cur;
      if (d_cur == 0.0) kept.on_b = true;
      // If cur is kept but the next vertex is cut, the edge leaving cur is partly kept: unchanged flag.
      out.push_back(kept);
    }
    d_prev = d_cur;
  }
}

// Collapses consecutive vertices closer than tol (they come from vertices lying on clip lines),
// merging their flags, so that the crossing-point search sees each geometric point once.
void remove_near_duplicates(ClipBuffer& poly, double tol) {
  if (poly.size() < 2) return;
  ClipBuffer::size_type w = 0;
  for (ClipBuffer::size_type r = 1; r < poly.size(); ++r) {
    if (length_squared(poly[r].p - poly[w].p) <= tol * tol) {
      poly[w].on_b = poly[w].on_b || poly[r].on_b;
      poly[w].edge_on_a = poly[r].edge_on_a;
    } else {
      poly[++w] = poly[r];
    }
  }
  poly.resize(w + 1);
  while (poly.size() > 1 && length_squared(poly.back().p - poly.front().p) <= tol * tol) {
    poly.front().on_b = poly.front().on_b || poly.back().on_b;
    poly.pop_back();
  }
}

double coordinate_scale(std::span<const Vec2> a) {
  double s = 0.0;
  for (Vec2 v : a) s = std::max({s, std::abs(v.x), std::abs(v.y)});
  return s;
}

// Area, centroid and crossing points of the clipped polygon. A vertex lies on a's boundary when one of
// the two edges at it is part of a's boundary; a crossing point is on both boundaries.
bool finish(ClipBuffer& poly, double scale, Overlap& out, Polygon* polygon) {
  out = Overlap{};
  const double tol = 1e-13 * scale;
  remove_near_duplicates(poly, tol);
  if (poly.size() < 3) return false;
  const Vec2 o = poly[0].p;
  double twice = 0.0;
  Vec2 acc{};
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
    const Vec2 a = poly[i].p - o;
    const Vec2 b = poly[i + 1].p - o;
    const double w = cross(a, b);
    twice += w;
    acc += w * (a + b);
  }
  if (!(twice > 0.0)) return false;
  out.area = 0.5 * twice;
  out.centroid = o + acc / (3.0 * twice);
  const std::size_t n = poly.size();
  double best = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool on_a_i = poly[i].edge_on_a || poly[(i + n - 1) % n].edge_on_a;
    if (!(on_a_i && poly[i].on_b)) continue;
    ++out.n_crossings;
    for (std::size_t j = 0; j < i; ++j) {
      const bool on_a_j = poly[j].edge_on_a || poly[(j + n - 1) % n].edge_on_a;
      if (!(on_a_j && poly[j].on_b)) continue;
      const double d2 = length_squared(poly[i].p - poly[j].p);
      if (d2 > best) {
        best = d2;
        out.p1 = poly[j].p;
        out.p2 = poly[i].p;
      }
    }
  }
  if (polygon) {
    polygon->clear();
    for (const ClipVertex& v : poly) polygon->push_back(v.p);
  }
  return true;
}

void load(std::span<const Vec2> a, ClipBuffer& buf) {
  buf.clear();
  for (Vec2 v : a) buf.push_back({v, false, true});
}

}  // namespace

bool convex_overlap(std::span<const Vec2> a, std::span<const Vec2> b, Overlap& out, Polygon* polygon) {
  // Scratch buffers are per thread so that the kernel stays pure and allocation-free after warm-up.
  thread_local ClipBuffer buf0;
  thread_local ClipBuffer buf1;
  load(a, buf0);
  ClipBuffer* cur = &buf0;
  ClipBuffer* next = &buf1;
  const std::size_t m = b.size();
  for (std::size_t k = 0; k < m && !cur->empty(); ++k) {
    const Vec2 o = b[k];
    clip_by_line(*cur, o, b[(k + 1) % m] - o, *next);
    std::swap(cur, next);
  }
  if (cur->size() < 3) {
    out = Overlap{};
    return false;
  }
  return finish(*cur, std::max(coordinate_scale(a), coordinate_scale(b)), out, polygon);
}

bool halfplane_overlap(std::span<const Vec2> a, Vec2 point, Vec2 normal, Overlap& out, Polygon* polygon) {
  thread_local ClipBuffer buf0;
  thread_local ClipBuffer buf1;
  load(a, buf0);
  // Keep dot(normal, x - point) <= 0, i.e. cross(e, x - point) >= 0 with e = perp(normal).
  clip_by_line(buf0, point, perp(normal), buf1);
  if (buf1.size() < 3) {
    out = Overlap{};
    return false;
  }
  return finish(buf1, std::max(coordinate_scale(a), std::max(std::abs(point.x), std::abs(point.y))), out,
                polygon);
}

}  // namespace talus
