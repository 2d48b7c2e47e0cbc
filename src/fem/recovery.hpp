#pragma once
// The recovery of element stresses from nodal displacements (BodyModelOptions::stress_recovery): the
// compatible stress (D B)_e u_e of every element and, for the edge-smoothed recoveries, the smoothing
// sigma_e <- sum_t M_et sigma_t. D is the same in every element, so smoothing the stresses is smoothing
// the strains. Stresses tension positive, Pa.
#include <cstddef>
#include <vector>

#include "fem/cst.hpp"
#include "fem/mesh.hpp"
#include "fem/options.hpp"

namespace talus::fem {

class Recovery {
 public:
  Recovery() = default;
  // For `mesh` with its elements' geometry `geo`, areas `areas` (m^2) and the constitutive matrix `d`.
  Recovery(const Mesh& mesh, const std::vector<CstGeometry>& geo, const std::vector<double>& areas,
           const Mat3& d, StressRecovery kind);

  // sxx, syy, sxy (n_e each) of the nodal displacements u (2 n_nodes, m), smoothed.
  void stresses(const double* u, double* sxx, double* syy, double* sxy, std::vector<double>& tmp) const;
  // The smoothing alone (a no-op for kCompatible), on stresses already recovered.
  void smooth(double* sxx, double* syy, double* sxy, std::vector<double>& tmp) const;
  std::size_t memory_bytes() const;

 private:
  void build_smoothing(const Mesh& mesh, const std::vector<double>& areas, StressRecovery kind);

  int n_elements_ = 0;
  // Shape-function gradients gx[3 e + i], gy[3 e + i] (1/m) and the element's DOF base 2 n_i, structure
  // of arrays for the check's recovery loop; D is applied per element from d11_, d12_, d33_ (Pa). 60 bytes
  // per element instead of the 156 of D B and the node triple.
  std::vector<double> gx_, gy_;
  std::vector<int> dof_;
  double d11_ = 0.0, d12_ = 0.0, d33_ = 0.0;
  // M in CSR (<= 4 entries per row), empty for kCompatible.
  std::vector<int> smooth_ptr_, smooth_idx_;
  std::vector<double> smooth_w_;
};

}  // namespace talus::fem
