#include "geometry/split.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace talus {

std::optional<SplitResult> split_by_line(std::span<const Vec2> poly, Vec2 point, Vec2 direction) {
  const std::size_t n = poly.size();
  const Vec2 dir = normalized(direction);
  if (n < 3 || length_squared(dir) == 0.0) return std::nullopt;
  // Signed distances to the line; values within tol count as on the line, so a cut through a vertex
  // puts that vertex in both parts instead of creating a near-duplicate crossing point.
  double scale = 0.0;
  for (Vec2 v : poly) scale = std::max(scale, length(v - point));
  const double tol = 1e-12 * scale;
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = cross(dir, poly[i] - point);
    if (std::abs(d[i]) <= tol) d[i] = 0.0;
  }
  SplitResult out;
  int n_cuts = 0;
  auto add_cut = [&](Vec2 x) {
    if (n_cuts == 0) out.cut_a = x;
    if (n_cuts == 1) out.cut_b = x;
    ++n_cuts;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (d[i] >= 0.0) out.left.push_back(poly[i]);
    if (d[i] <= 0.0) out.right.push_back(poly[i]);
    if (d[i] == 0.0) add_cut(poly[i]);
    if ((d[i] > 0.0 && d[j] < 0.0) || (d[i] < 0.0 && d[j] > 0.0)) {
      const double t = d[i] / (d[i] - d[j]);
      const Vec2 x = poly[i] + t * (poly[j] - poly[i]);
      out.left.push_back(x);
      out.right.push_back(x);
      add_cut(x);
    }
  }
  if (n_cuts != 2 || out.left.size() < 3 || out.right.size() < 3) return std::nullopt;
  if (!(signed_area(out.left) > 0.0) || !(signed_area(out.right) > 0.0)) return std::nullopt;
  return out;
}

}  // namespace talus
