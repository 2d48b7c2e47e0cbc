#include "fem/recovery.hpp"

#include <algorithm>

#include "core/simd.hpp"

namespace talus::fem {
namespace {

// Element stresses from nodal displacements: strain from the shape-function gradients, then the isotropic
// D. The same arithmetic as (D B)_e u_e up to rounding. Cloned for AVX2 and AVX-512: it runs at every
// analysis on the influence path.
TALUS_SIMD_CLONES void recover(int ne, const double* __restrict gx, const double* __restrict gy,
                               const int* __restrict dof, const double* __restrict u, double d11, double d12,
                               double d33, double* __restrict sxx, double* __restrict syy,
                               double* __restrict sxy) {
  for (int e = 0; e < ne; ++e) {
    double exx = 0.0, eyy = 0.0, gam = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double ux = u[dof[3 * e + i]], uy = u[dof[3 * e + i] + 1];
      exx += gx[3 * e + i] * ux;
      eyy += gy[3 * e + i] * uy;
      gam += gy[3 * e + i] * ux + gx[3 * e + i] * uy;
    }
    sxx[e] = d11 * exx + d12 * eyy;
    syy[e] = d12 * exx + d11 * eyy;
    sxy[e] = d33 * gam;
  }
}

}  // namespace

Recovery::Recovery(const Mesh& mesh, const std::vector<CstGeometry>& geo, const std::vector<double>& areas,
                   const Mat3& d, StressRecovery kind)
    : n_elements_(static_cast<int>(mesh.elements.size())) {
  const std::size_t ne = mesh.elements.size();
  gx_.resize(3 * ne);
  gy_.resize(3 * ne);
  dof_.resize(3 * ne);
  d11_ = d[0][0], d12_ = d[0][1], d33_ = d[2][2];
  for (std::size_t e = 0; e < ne; ++e)
    for (int i = 0; i < 3; ++i) {
      gx_[3 * e + i] = geo[e].dndx[i];
      gy_[3 * e + i] = geo[e].dndy[i];
      dof_[3 * e + i] = 2 * mesh.elements[e][i];
    }
  build_smoothing(mesh, areas, kind);
}

void Recovery::build_smoothing(const Mesh& mesh, const std::vector<double>& areas, StressRecovery kind) {
  if (kind == StressRecovery::kCompatible) return;
  const int ne = n_elements_;
  // Per element: its three edges' neighbour (or -1), in the edges' sorted order.
  std::vector<std::array<int, 3>> nbr(ne, {-1, -1, -1});
  std::vector<int> fill(ne, 0);
  for (const MeshEdge& edge : mesh_edges(mesh)) {
    nbr[edge.e0][fill[edge.e0]++] = edge.e1;
    if (edge.e1 >= 0) nbr[edge.e1][fill[edge.e1]++] = edge.e0;
  }
  smooth_ptr_.push_back(0);
  for (int e = 0; e < ne; ++e) {
    // Edge domain k: eps_k = (A_e eps_e + A_n eps_n) / (A_e + A_n), domain area A_k = (A_e + A_n) / 3.
    double we[3], wn[3], ak[3], asum = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int n = nbr[e][k];
      const double tot = areas[e] + (n >= 0 ? areas[n] : 0.0);
      we[k] = areas[e] / tot;
      wn[k] = n >= 0 ? areas[n] / tot : 0.0;
      ak[k] = tot / 3.0;
      asum += ak[k];
    }
    double self = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double c = kind == StressRecovery::kEdgeMean ? 1.0 / 3.0 : ak[k] / asum;
      self += c * we[k];
      if (nbr[e][k] >= 0) {
        smooth_idx_.push_back(nbr[e][k]);
        smooth_w_.push_back(c * wn[k]);
      }
    }
    smooth_idx_.push_back(e);
    smooth_w_.push_back(self);
    smooth_ptr_.push_back(static_cast<int>(smooth_idx_.size()));
  }
}

void Recovery::stresses(const double* u, double* sxx, double* syy, double* sxy,
                        std::vector<double>& tmp) const {
  recover(n_elements_, gx_.data(), gy_.data(), dof_.data(), u, d11_, d12_, d33_, sxx, syy, sxy);
  smooth(sxx, syy, sxy, tmp);
}

void Recovery::smooth(double* sxx, double* syy, double* sxy, std::vector<double>& tmp) const {
  if (smooth_ptr_.empty()) return;
  const int ne = n_elements_;
  tmp.resize(3 * static_cast<std::size_t>(ne));
  std::copy(sxx, sxx + ne, tmp.begin());
  std::copy(syy, syy + ne, tmp.begin() + ne);
  std::copy(sxy, sxy + ne, tmp.begin() + 2 * ne);
  for (int e = 0; e < ne; ++e) {
    double a = 0.0, b = 0.0, c = 0.0;
    for (int q = smooth_ptr_[e]; q < smooth_ptr_[e + 1]; ++q) {
      const int t = smooth_idx_[q];
      const double w = smooth_w_[q];
      a += w * tmp[t];
      b += w * tmp[ne + t];
      c += w * tmp[2 * ne + t];
    }
    sxx[e] = a, syy[e] = b, sxy[e] = c;
  }
}

std::size_t Recovery::memory_bytes() const {
  return (gx_.size() + gy_.size() + smooth_w_.size()) * sizeof(double) +
         (dof_.size() + smooth_ptr_.size() + smooth_idx_.size()) * sizeof(int);
}

}  // namespace talus::fem
