#pragma once
// The stress influence of a body's FE model in double precision, as its constructor solved for it, lent
// to a caller while the model is built (BodyModel's `on_influence`): whoever derives data of its own from
// it (the breakage screen's stress bounds) needs it before the model keeps it in its storage form.
#include <Eigen/LU>
#include <array>
#include <span>
#include <vector>

#include "core/vec2.hpp"

namespace talus::fem {

class RelievedStresses {
 public:
  // stress: 3 n_e per boundary DOF column, stress_body: 3 n_e per body-force pattern (tension positive,
  // Pa per N or per N/m^2); nodes: the boundary nodes' positions (m); pattern_totals[p]: the net force x, y
  // (N) and moment about the origin (N m) of a unit coefficient of pattern p.
  RelievedStresses(int n_elements, const std::vector<double>& stress, const std::vector<double>& stress_body,
                   std::span<const Vec2> nodes, const std::array<std::array<double, 3>, 3>& pattern_totals);

  int n_elements() const { return n_elements_; }
  int n_boundary() const { return static_cast<int>(nodes_.size()); }
  // The element stresses [sxx(n_e), syy(n_e), sxy(n_e)] (3 n_e, Pa/N) of a unit force along x (d = 0) or
  // y (d = 1) at boundary node k when the body's inertia balances it: the body-force patterns whose
  // coefficients cancel its net force and moment are added, as in a load case with inertia. Any set of
  // forces in equilibrium - loads plus support reactions, or loads plus the d'Alembert body force -
  // causes the sum of these columns weighted by its boundary nodal forces (inertia relief: the balancing
  // body force of a sum is the sum of the balancing body forces, zero for a self-equilibrated set).
  void column(int k, int d, std::span<double> out) const;

 private:
  int n_elements_;
  const std::vector<double>& stress_;
  const std::vector<double>& stress_body_;
  std::span<const Vec2> nodes_;
  Eigen::PartialPivLU<Eigen::Matrix3d> lu_;  // of M(c, p) = pattern_totals[p][c]
};

}  // namespace talus::fem
