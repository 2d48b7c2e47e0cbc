#include "geometry/intersection.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace talus {
namespace {

// A vertex of the polygon being clipped, with what we know of the edge from it to the next vertex:
// edge_on_a: the edge is part of polygon a's boundary;
// edge_on_b: the edge runs along a clip line, i.e. along b's boundary. Both at once means a and b share
// that stretch of boundary (collinear edges, as in face-to-face contact of aligned particles).
// Plain data without member initialisers, so that the stack buffers below cost nothing to create.
struct ClipVertex {
  double x;
  double y;
  bool edge_on_a;
  bool edge_on_b;
  Vec2 p() const { return {x, y}; }
};

// Stack capacity per buffer. A clip adds at most one vertex per sign change of the side function, so
// an output never exceeds twice its input; 64 covers every particle-sized pair with room to spare.
constexpr std::size_t kStackVertices = 64;

// Clips in[0, n) by the half-plane side(x) >= 0, given d[i] = side(in[i]) with side(x) = cross(e, x - o)
// (left of o + s e), into out, which must hold 2 n vertices. Returns the output size.
std::size_t clip_by_line(const ClipVertex* in, const double* d, std::size_t n, ClipVertex* out) {
  if (n == 0) return 0;
  std::size_t k = 0;
  const ClipVertex* prev = &in[n - 1];
  double d_prev = d[n - 1];
  for (std::size_t i = 0; i < n; ++i) {
    const ClipVertex& cur = in[i];
    const double d_cur = d[i];
    const bool prev_in = d_prev >= 0.0;
    const bool cur_in = d_cur >= 0.0;
    if (prev_in != cur_in) {
      // The edge prev -> cur crosses the line: the crossing point lies on b's boundary, and the piece
      // of the edge that is kept keeps the edge's flags.
      const double t = d_prev / (d_prev - d_cur);
      const Vec2 x = prev->p() + t * (cur.p() - prev->p());
      // Entering (prev out, cur in): the edge x -> cur is part of prev -> cur.
      // Leaving (prev in, cur out): the next output edge runs along the clip line, not along a.
      out[k++] =
          cur_in ? ClipVertex{x.x, x.y, prev->edge_on_a, prev->edge_on_b} : ClipVertex{x.x, x.y, false, true};
    }
    if (cur_in) {
      // If cur is kept but the next vertex is cut, the edge leaving cur is partly kept: unchanged flags.
      // If both its ends are on the line, the edge lies along it.
      out[k] = cur;
      if (d_cur == 0.0 && d[i + 1 == n ? 0 : i + 1] == 0.0) out[k].edge_on_b = true;
      ++k;
    }
    d_prev = d_cur;
    prev = &cur;
  }
  return k;
}

// Collapses consecutive vertices closer than tol (they come from vertices lying on clip lines),
// merging their flags, so that the crossing-point search sees each geometric point once.
std::size_t remove_near_duplicates(ClipVertex* poly, std::size_t n, double tol) {
  if (n < 2) return n;
  const double tol2 = tol * tol;
  std::size_t w = 0;
  for (std::size_t r = 1; r < n; ++r) {
    if (length_squared(poly[r].p() - poly[w].p()) <= tol2) {
      poly[w].edge_on_a = poly[r].edge_on_a;  // the merged vertex leaves along r's edge
      poly[w].edge_on_b = poly[r].edge_on_b;
    } else {
      poly[++w] = poly[r];
    }
  }
  n = w + 1;
  while (n > 1 && length_squared(poly[n - 1].p() - poly[0].p()) <= tol2) --n;
  return n;
}

// Area and centroid of poly[0, n) by a fan from its first vertex; false if not positive.
bool area_and_centroid(const ClipVertex* poly, std::size_t n, Overlap& out) {
  const Vec2 o = poly[0].p();
  double twice = 0.0;
  Vec2 acc{};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 a = poly[i].p() - o;
    const Vec2 b = poly[i + 1].p() - o;
    const double w = cross(a, b);
    twice += w;
    acc += w * (a + b);
  }
  if (!(twice > 0.0)) return false;
  out.area = 0.5 * twice;
  out.centroid = o + acc / (3.0 * twice);
  return true;
}

enum class EdgeKind { kA, kB, kShared };

EdgeKind kind(const ClipVertex& v) {
  if (!v.edge_on_b) return EdgeKind::kA;
  return v.edge_on_a ? EdgeKind::kShared : EdgeKind::kB;
}

// The point halfway along the shared run of `len` edges starting at vertex `first`: a shared stretch is
// the limit of a crossing that could sit at either of its ends, so its middle is the unbiased choice.
Vec2 run_midpoint(const ClipVertex* poly, std::size_t n, std::size_t first, std::size_t len) {
  double half = 0.0;
  for (std::size_t e = 0; e < len; ++e) {
    half += 0.5 * length(poly[(first + e + 1) % n].p() - poly[(first + e) % n].p());
  }
  for (std::size_t e = 0; e < len; ++e) {
    const Vec2 u = poly[(first + e) % n].p();
    const Vec2 v = poly[(first + e + 1) % n].p();
    const double l = length(v - u);
    if (half <= l && l > 0.0) return u + (half / l) * (v - u);
    half -= l;
  }
  return poly[(first + len) % n].p();
}

// Calls visit(point) for every crossing of the two boundaries, in vertex order: wherever the overlap's
// boundary switches from a's boundary to b's or back. A shared stretch between an a-edge and a b-edge
// is one crossing (at its middle); a shared stretch with a's (or b's) boundary on both sides is a
// tangency, not a crossing. Without shared edges this is exactly the set of vertices between an a-edge
// and a b-edge.
template <class Visit>
void for_each_crossing(const ClipVertex* poly, std::size_t n, Visit&& visit) {
  // The state on arrival at vertex 0: the last non-shared edge before it and the shared run since.
  std::size_t back = n;
  while (back > 0 && kind(poly[back - 1]) == EdgeKind::kShared) --back;
  if (back == 0) return;  // all shared: the boundaries coincide
  EdgeKind last = kind(poly[back - 1]);
  std::size_t run_first = back % n;
  std::size_t run_len = n - back;
  for (std::size_t i = 0; i < n; ++i) {
    const EdgeKind k = kind(poly[i]);
    if (k == EdgeKind::kShared) {
      if (run_len++ == 0) run_first = i;
      continue;
    }
    if (k != last) visit(run_len == 0 ? poly[i].p() : run_midpoint(poly, n, run_first, run_len));
    last = k;
    run_len = 0;
  }
}

// Crossing points in order, on the stack up to a size no particle pair reaches, then on the heap.
class CrossingList {
 public:
  void push(Vec2 p) {
    if (count_ < kInline) {
      x_[count_] = p.x;
      y_[count_] = p.y;
    } else {
      spill_.push_back(p);
    }
    ++count_;
  }
  std::size_t size() const { return count_; }
  Vec2 operator[](std::size_t i) const { return i < kInline ? Vec2{x_[i], y_[i]} : spill_[i - kInline]; }

 private:
  static constexpr std::size_t kInline = 16;
  double x_[kInline];
  double y_[kInline];
  std::size_t count_ = 0;
  std::vector<Vec2> spill_;
};

// Counts the crossings and reports the two farthest apart as p1, p2 (p1 the earlier one).
void find_crossings(const ClipVertex* poly, std::size_t n, Overlap& out) {
  CrossingList c;
  for_each_crossing(poly, n, [&c](Vec2 p) { c.push(p); });
  out.n_crossings = static_cast<int>(c.size());
  double best = -1.0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const double d2 = length_squared(c[i] - c[j]);
      if (d2 > best) {
        best = d2;
        out.p1 = c[j];
        out.p2 = c[i];
      }
    }
  }
}

bool finish(ClipVertex* poly, std::size_t n, double scale, Overlap& out, Polygon* polygon) {
  out = Overlap{};
  n = remove_near_duplicates(poly, n, 1e-13 * scale);
  if (n < 3 || !area_and_centroid(poly, n, out)) {
    out = Overlap{};
    return false;
  }
  if (polygon) {
    polygon->clear();
    for (std::size_t i = 0; i < n; ++i) polygon->push_back(poly[i].p());
  }
  find_crossings(poly, n, out);
  return true;
}

enum class Side { kAllIn, kAllOut, kMixed };

// Where poly[0, n) lies relative to the clip line. In a shallow DEM contact most of b's edges have all
// of a strictly inside; such a clip would copy its input unchanged, so the caller skips it (and stops
// at once when all of a is strictly outside). Written so that a NaN side counts as mixed, which leaves
// NaN inputs to the full clip exactly as before.
// The sides are stored in d for the clip itself.
Side classify(const ClipVertex* poly, std::size_t n, Vec2 o, Vec2 e, double* d) {
  bool all_in = true;
  bool all_out = true;
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = cross(e, poly[i].p() - o);
    all_in &= d[i] > 0.0;  // & rather than &&: no branch per vertex
    all_out &= d[i] < 0.0;
  }
  if (all_in) return Side::kAllIn;
  return all_out ? Side::kAllOut : Side::kMixed;
}

// Ping-pong buffers on the stack, so the hot path neither allocates nor touches thread-local storage.
// `get` declines when a clip could outgrow them.
struct StackBuffers {
  ClipVertex v[2][kStackVertices];
  double d[kStackVertices];
  ClipVertex* get(int which, std::size_t n) { return n <= kStackVertices ? v[which] : nullptr; }
  double* sides(std::size_t n) { return n <= kStackVertices ? d : nullptr; }
};

// Per-thread heap buffers for polygons too large for the stack, grown on demand and then reused.
struct HeapBuffers {
  ClipVertex* get(int which, std::size_t n) {
    thread_local std::vector<ClipVertex> v[2];
    if (v[which].size() < n) v[which].resize(n);
    return v[which].data();
  }
  double* sides(std::size_t n) {
    thread_local std::vector<double> d;
    if (d.size() < n) d.resize(n);
    return d.data();
  }
};

// Loads a into buffer 0 with every edge on a's boundary and none (yet) on b's.
template <class Buffers>
ClipVertex* load(std::span<const Vec2> a, Buffers& buf) {
  ClipVertex* out = buf.get(0, a.size());
  if (out) {
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = {a[i].x, a[i].y, true, false};
  }
  return out;
}

// Clips a by every edge of b. Returns the buffer holding the result (size in n), or nullptr when the
// buffers cannot hold an intermediate polygon.
template <class Buffers>
ClipVertex* clip_convex(std::span<const Vec2> a, std::span<const Vec2> b, Buffers& buf, std::size_t& n) {
  ClipVertex* cur = load(a, buf);
  if (!cur) return nullptr;
  n = a.size();
  int which = 0;
  const std::size_t m = b.size();
  for (std::size_t k = 0; k < m && n > 0; ++k) {
    const Vec2 o = b[k];
    const Vec2 e = b[k + 1 == m ? 0 : k + 1] - o;
    double* d = buf.sides(n);
    if (!d) return nullptr;
    const Side side = classify(cur, n, o, e, d);
    if (side == Side::kAllIn) continue;
    if (side == Side::kAllOut) {
      n = 0;
      break;
    }
    ClipVertex* next = buf.get(1 - which, 2 * n);
    if (!next) return nullptr;
    n = clip_by_line(cur, d, n, next);
    cur = next;
    which = 1 - which;
  }
  return cur;
}

// Keeps dot(normal, x - point) <= 0, i.e. cross(e, x - point) >= 0 with e = perp(normal).
template <class Buffers>
ClipVertex* clip_halfplane(std::span<const Vec2> a, Vec2 point, Vec2 normal, Buffers& buf, std::size_t& n) {
  ClipVertex* in = load(a, buf);
  ClipVertex* out = in ? buf.get(1, 2 * a.size()) : nullptr;
  double* d = out ? buf.sides(a.size()) : nullptr;
  if (!d) return nullptr;
  classify(in, a.size(), point, perp(normal), d);
  n = clip_by_line(in, d, a.size(), out);
  return out;
}

}  // namespace

bool convex_overlap(std::span<const Vec2> a, std::span<const Vec2> b, Overlap& out, Polygon* polygon) {
  // Fewer than 3 vertices bound no area; without this guard an empty b (no clip lines) would return a.
  if (a.size() < 3 || b.size() < 3) {
    out = Overlap{};
    return false;
  }
  std::size_t n = 0;
  StackBuffers stack;
  ClipVertex* poly = clip_convex(a, b, stack, n);
  HeapBuffers heap;
  if (!poly) poly = clip_convex(a, b, heap, n);
  if (n < 3) {
    out = Overlap{};
    return false;
  }
  return finish(poly, n, std::max(coordinate_scale(a), coordinate_scale(b)), out, polygon);
}

bool halfplane_overlap(std::span<const Vec2> a, Vec2 point, Vec2 normal, Overlap& out, Polygon* polygon) {
  std::size_t n = 0;
  StackBuffers stack;
  ClipVertex* poly = clip_halfplane(a, point, normal, stack, n);
  HeapBuffers heap;
  if (!poly) poly = clip_halfplane(a, point, normal, heap, n);
  if (n < 3) {
    out = Overlap{};
    return false;
  }
  return finish(poly, n, std::max(coordinate_scale(a), std::max(std::abs(point.x), std::abs(point.y))), out,
                polygon);
}

}  // namespace talus
