#include "geometry/separation.hpp"

#include <algorithm>
#include <cmath>

#include "core/assert.hpp"
#include "geometry/polygon.hpp"

namespace talus {
namespace {

// Every vertex of q strictly outside (right of) the line of p's edge k, by the margin. cross(e, x - o) is
// |e| times the signed distance; the clip rounds its points by a few ulp of the largest coordinate of
// the two polygons (at most `scale`), so the margin is 1e-12 of that times |e|_1 >= |e|. The flags are
// combined with & (no branch per vertex); a NaN coordinate of q or of the edge makes a comparison false.
bool edge_separates(std::span<const Vec2> p, std::size_t k, std::span<const Vec2> q, double scale) {
  const Vec2 o = p[k];
  const Vec2 e = p[k + 1 == p.size() ? 0 : k + 1] - o;
  const double margin = 1e-12 * scale * (std::abs(e.x) + std::abs(e.y));
  bool out = true;
  for (Vec2 x : q) out &= cross(e, x - o) < -margin;
  return out;
}

double pair_scale(std::span<const Vec2> a, std::span<const Vec2> b) {
  return std::max(coordinate_scale(a), coordinate_scale(b));
}

}  // namespace

bool separated_by(std::span<const Vec2> a, std::span<const Vec2> b, int code, double scale) {
  if (code < 0 || a.size() < 3 || b.size() < 3) return false;
  TALUS_ASSERT(!(scale < pair_scale(a, b) * (1.0 - 1e-9)));  // the caller's bound
  const auto k = static_cast<std::size_t>(code);
  if (k < b.size()) return edge_separates(b, k, a, scale);
  return k - b.size() < a.size() && edge_separates(a, k - b.size(), b, scale);
}

bool separated_by(std::span<const Vec2> a, std::span<const Vec2> b, int code) {
  return separated_by(a, b, code, pair_scale(a, b));
}

int find_separating_edge(std::span<const Vec2> a, std::span<const Vec2> b) {
  if (a.size() < 3 || b.size() < 3) return kNoSeparation;
  const double scale = pair_scale(a, b);
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (edge_separates(b, k, a, scale)) return static_cast<int>(k);
  }
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (edge_separates(a, k, b, scale)) return static_cast<int>(b.size() + k);
  }
  return kNoSeparation;
}

}  // namespace talus
