#include "fem/relieved_stresses.hpp"

namespace talus::fem {

RelievedStresses::RelievedStresses(int n_elements, const std::vector<double>& stress,
                                   const std::vector<double>& stress_body, std::span<const Vec2> nodes,
                                   const std::array<std::array<double, 3>, 3>& pattern_totals)
    : n_elements_(n_elements), stress_(stress), stress_body_(stress_body), nodes_(nodes) {
  Eigen::Matrix3d m;
  for (int p = 0; p < 3; ++p)
    for (int c = 0; c < 3; ++c) m(c, p) = pattern_totals[p][c];
  lu_ = m.partialPivLu();
}

void RelievedStresses::column(int k, int d, std::span<double> out) const {
  // The body-force coefficients that cancel the unit force's net force and moment, as BodyModel::balance
  // computes them for a load case with inertia.
  const std::size_t len = 3 * static_cast<std::size_t>(n_elements_);
  const Vec2 x = nodes_[k];
  const Vec2 f = d == 0 ? Vec2{1.0, 0.0} : Vec2{0.0, 1.0};
  const Eigen::Vector3d c = lu_.solve(-Eigen::Vector3d(f.x, f.y, cross(x, f)));
  const double* s = &stress_[static_cast<std::size_t>(2 * k + d) * len];
  const double* b = stress_body_.data();
  for (std::size_t i = 0; i < len; ++i)
    out[i] = s[i] + c[0] * b[i] + c[1] * b[len + i] + c[2] * b[2 * len + i];
}

}  // namespace talus::fem
