#include "screen/bounds.hpp"

#include <algorithm>
#include <cmath>

namespace talus::screen {
namespace {

// Upper bound on max over unit vectors u of |u_x A + u_y B|_2, for two symmetric 2x2 tensors given as
// (xx, yy, xy). T(u) = u_x A + u_y B has the eigenvalues p(u) +- r(u), so |T(u)|_2 = |p(u)| + r(u), with
// the mean p(u) = c . u, c = (tr A, tr B) / 2, and the radius r(u) = |H u|, H = [[(A_xx - A_yy) / 2,
// (B_xx - B_yy) / 2], [A_xy, B_xy]]. Hence max_u |T(u)|_2 <= |c| + |H|_2, where |H|_2^2 is the larger
// eigenvalue of H^T H, (F + sqrt(F^2 - 4 det(H)^2)) / 2 with F = |H|_F^2.
double pair_norm_bound(const double a[3], const double b[3]) {
  const double ca = 0.5 * (a[0] + a[1]), cb = 0.5 * (b[0] + b[1]);
  const double h11 = 0.5 * (a[0] - a[1]), h12 = 0.5 * (b[0] - b[1]), h21 = a[2], h22 = b[2];
  const double f = h11 * h11 + h12 * h12 + h21 * h21 + h22 * h22;
  const double det = h11 * h22 - h12 * h21;
  const double h = std::sqrt(0.5 * (f + std::sqrt(std::max(f * f - 4.0 * det * det, 0.0))));
  return std::hypot(ca, cb) + h;
}

}  // namespace

Bounds::Bounds(const fem::RelievedStresses& s) : n_elements_(s.n_elements()) {
  const int nb = s.n_boundary(), ne = s.n_elements();
  const std::size_t len = 3 * static_cast<std::size_t>(ne);
  std::vector<double> col(2 * len);
  levels_.assign(static_cast<std::size_t>(nb) * ne, 0);
  scale_.assign(nb, 0.0);
  node_.assign(nb, 0.0);
  std::vector<double> exact(ne);
  for (int k = 0; k < nb; ++k) {
    s.column(k, 0, {col.data(), len});
    s.column(k, 1, {col.data() + len, len});
    double top = 0.0;
    for (int e = 0; e < ne; ++e) {
      const double a[3] = {col[e], col[ne + e], col[2 * ne + e]};
      const double b[3] = {col[len + e], col[len + ne + e], col[len + 2 * ne + e]};
      // The relative margin covers the rounding of the bound itself.
      exact[e] = pair_norm_bound(a, b) * (1.0 + 1e-9);
      top = std::max(top, exact[e]);
    }
    // 65535 levels of `scale` span [0, top] with room for the rounding of q * scale; each level is the
    // smallest whose value is at or above the bound.
    constexpr double kLevels = 65535.0;
    const double scale = top > 0.0 ? top * (1.0 + 1e-12) / kLevels : 1.0;
    std::uint16_t* column = &levels_[static_cast<std::size_t>(k) * ne];
    for (int e = 0; e < ne; ++e) {
      double q = std::min(std::ceil(exact[e] / scale), kLevels);
      if (!(q >= 0.0)) q = kLevels;  // NaN: no bound (the screen then gives up on this element)
      while (q < kLevels && q * scale < exact[e]) q += 1.0;
      column[e] = static_cast<std::uint16_t>(q);
      node_[k] = std::max(node_[k], q * scale);
    }
    scale_[k] = scale;
  }
}

std::function<void(const fem::RelievedStresses&)> Bounds::into(Bounds& b) {
  return [&b](const fem::RelievedStresses& s) { b = Bounds(s); };
}

std::size_t Bounds::memory_bytes() const {
  return levels_.size() * sizeof(std::uint16_t) + (scale_.size() + node_.size()) * sizeof(double);
}

}  // namespace talus::screen
