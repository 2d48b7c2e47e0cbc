#include "geometry/separation.hpp"

#include <algorithm>
#include <cmath>

namespace talus {
namespace {

// Every vertex of q strictly outside (right of) the line of p's edge k, by the margin: cross(e, x - o)
// is |e| times the signed distance, so the margin is 1e-12 of the magnitude of the coordinates involved
// times |e|_1 >= |e|. Written without branches per vertex (& on the flags); NaN gives false.
bool edge_separates(std::span<const Vec2> p, std::size_t k, std::span<const Vec2> q) {
  const Vec2 o = p[k];
  const Vec2 e = p[k + 1 == p.size() ? 0 : k + 1] - o;
  const double magnitude = std::max(std::abs(o.x), std::abs(o.y)) +
                           std::max(std::abs(q[0].x), std::abs(q[0].y)) + std::abs(e.x) + std::abs(e.y);
  const double margin = 1e-12 * magnitude * (std::abs(e.x) + std::abs(e.y));
  bool out = true;
  for (Vec2 x : q) out &= cross(e, x - o) < -margin;
  return out;
}

}  // namespace

bool separated_by(std::span<const Vec2> a, std::span<const Vec2> b, int code) {
  if (code < 0 || a.size() < 3 || b.size() < 3) return false;
  const auto k = static_cast<std::size_t>(code);
  if (k < b.size()) return edge_separates(b, k, a);
  return k - b.size() < a.size() && edge_separates(a, k - b.size(), b);
}

int find_separating_edge(std::span<const Vec2> a, std::span<const Vec2> b) {
  if (a.size() < 3 || b.size() < 3) return kNoSeparation;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (edge_separates(b, k, a)) return static_cast<int>(k);
  }
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (edge_separates(a, k, b)) return static_cast<int>(b.size() + k);
  }
  return kNoSeparation;
}

}  // namespace talus
