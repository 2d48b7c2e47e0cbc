#include "fem/influence.hpp"

#include <utility>

#include "core/prefetch.hpp"
#include "core/simd.hpp"
#include "fem/workspace.hpp"

namespace talus::fem {
namespace {

// sigma += f * column, for the three stress components at once. Cloned for AVX2 and AVX-512 with a plain
// SSE2 fallback, chosen at load time.
TALUS_SIMD_CLONES void axpy3(int ne, const double* __restrict col, double f, double* __restrict sx,
                             double* __restrict sy, double* __restrict sxy) {
  for (int e = 0; e < ne; ++e) sx[e] += f * col[e];
  for (int e = 0; e < ne; ++e) sy[e] += f * col[ne + e];
  for (int e = 0; e < ne; ++e) sxy[e] += f * col[2 * ne + e];
}
TALUS_SIMD_CLONES void axpy3f(int ne, const float* __restrict col, double f, double* __restrict sx,
                              double* __restrict sy, double* __restrict sxy) {
  for (int e = 0; e < ne; ++e) sx[e] += f * static_cast<double>(col[e]);
  for (int e = 0; e < ne; ++e) sy[e] += f * static_cast<double>(col[ne + e]);
  for (int e = 0; e < ne; ++e) sxy[e] += f * static_cast<double>(col[2 * ne + e]);
}
TALUS_SIMD_CLONES void axpyd(int n, const double* __restrict col, double f, double* __restrict acc) {
  for (int i = 0; i < n; ++i) acc[i] += f * col[i];
}
// acc += fx col[0, n) + fy col[n, 2n): the two DOF columns of one boundary node.
TALUS_SIMD_CLONES void axpy2f(int n, const float* __restrict col, double fx, double fy,
                              double* __restrict acc) {
  for (int i = 0; i < n; ++i)
    acc[i] += fx * static_cast<double>(col[i]) + fy * static_cast<double>(col[n + i]);
}
TALUS_SIMD_CLONES void axpy2d(int n, const double* __restrict col, double fx, double fy,
                              double* __restrict acc) {
  for (int i = 0; i < n; ++i) acc[i] += fx * col[i] + fy * col[n + i];
}

}  // namespace

Influence::Influence(Columns c, int n_elements, int n_nodes, int n_boundary, bool displacement, bool single)
    : n_elements_(n_elements),
      n_nodes_(n_nodes),
      n_boundary_(n_boundary),
      displacement_(displacement),
      flex_(std::move(c.flex)),
      flex_body_(std::move(c.flex_body)) {
  std::vector<double>& columns = displacement ? c.displacement : c.stress;
  body_ = std::move(displacement ? c.displacement_body : c.stress_body);
  if (single)
    narrow_.assign(columns.begin(), columns.end());
  else
    wide_ = std::move(columns);
}

void Influence::stresses(Workspace& ws, const Recovery& recovery) const {
  if (displacement_)
    stresses_from_displacement_columns(ws, recovery);
  else
    stresses_from_stress_columns(ws);
}

void Influence::stresses_from_displacement_columns(Workspace& ws, const Recovery& recovery) const {
  // u = sum_j g_j U_j over the loaded boundary DOFs (+ body patterns), then sigma_e = (D B)_e u_e.
  const int ne = n_elements_;
  const int nd = 2 * n_nodes_;
  ws.uacc.assign(nd, 0.0);
  double* u = ws.uacc.data();
  // Boundary node k's two DOF columns are adjacent: one pass over both (the columns stream from memory).
  // While one node's columns are summed, the next loaded node's are asked for (core/prefetch.hpp): each
  // pair is a separate ~2 kB stretch of a model that is usually in main memory.
  const std::size_t m = ws.gb.size();
  auto loaded = [&](std::size_t k) { return ws.gb[k] != 0.0 || ws.gb[k + 1] != 0.0; };
  auto next_loaded = [&](std::size_t k) {
    while (k + 1 < m && !loaded(k)) k += 2;
    return k;
  };
  const bool single = !narrow_.empty();
  const std::size_t bytes = 2 * static_cast<std::size_t>(nd) * (single ? sizeof(float) : sizeof(double));
  auto columns = [&](std::size_t k) -> const void* {
    return single ? static_cast<const void*>(&narrow_[k * nd]) : static_cast<const void*>(&wide_[k * nd]);
  };
  std::size_t k = next_loaded(0);
  if (k + 1 < m) prefetch_range(columns(k), bytes);
  while (k + 1 < m) {
    const std::size_t next = next_loaded(k + 2);
    if (next + 1 < m) prefetch_range(columns(next), bytes);
    const double fx = ws.gb[k], fy = ws.gb[k + 1];
    if (single)
      axpy2f(nd, &narrow_[k * nd], fx, fy, u);
    else
      axpy2d(nd, &wide_[k * nd], fx, fy, u);
    k = next;
  }
  for (std::size_t p = 0; p < 3; ++p)
    if (ws.body[p] != 0.0) axpyd(nd, &body_[p * nd], ws.body[p], u);
  ws.sxx.resize(ne);
  ws.syy.resize(ne);
  ws.sxy.resize(ne);
  recovery.stresses(u, ws.sxx.data(), ws.syy.data(), ws.sxy.data(), ws.smooth_tmp);
}

void Influence::stresses_from_stress_columns(Workspace& ws) const {
  const int ne = n_elements_;
  const std::size_t len = 3 * static_cast<std::size_t>(ne);
  ws.sxx.assign(ne, 0.0);
  ws.syy.assign(ne, 0.0);
  ws.sxy.assign(ne, 0.0);
  // sigma = S g: one AXPY per loaded boundary DOF (a contact touches 2-4 nodes, so ~10 % of the columns).
  const bool single = !narrow_.empty();
  for (std::size_t j = 0; j < ws.gb.size(); ++j) {
    if (ws.gb[j] == 0.0) continue;
    if (single)
      axpy3f(ne, &narrow_[j * len], ws.gb[j], ws.sxx.data(), ws.syy.data(), ws.sxy.data());
    else
      axpy3(ne, &wide_[j * len], ws.gb[j], ws.sxx.data(), ws.syy.data(), ws.sxy.data());
  }
  for (std::size_t p = 0; p < 3; ++p)
    if (ws.body[p] != 0.0)
      axpy3(ne, &body_[p * len], ws.body[p], ws.sxx.data(), ws.syy.data(), ws.sxy.data());
}

std::size_t Influence::memory_bytes() const {
  return (wide_.size() + body_.size() + flex_.size() + flex_body_.size()) * sizeof(double) +
         narrow_.size() * sizeof(float);
}

}  // namespace talus::fem
