// BodyModel's pinned route: the support reactions of up to four well-posed constraints without inertia,
// from the saddle-point system of balance() assembled from the few boundary flexibility entries it needs
// and solved at fixed size (partial pivoting). balance() takes it whenever it applies; where the system is
// within round-off of singular it falls back to its rank-revealing LU, which decides between a solution
// and a mechanism.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/prefetch.hpp"
#include "fem/body_model.hpp"

namespace talus::fem {
namespace {

// Appends boundary node DOFs [dof, dof + 2) to `runs` (begin/end pairs), extending the last run when it
// ends there.
void append_to_runs(std::vector<int>& runs, int dof) {
  if (!runs.empty() && runs.back() == dof)
    runs.back() = dof + 2;
  else
    runs.insert(runs.end(), {dof, dof + 2});
}

// The rigid motions the supports hold: rows E_k = (d_x, d_y, (x_k x d) / size) of the saddle-point
// system. The system is regular when E has full column rank (the flexibility block A is positive definite
// on independent constraints); demand a smallest eigenvalue of E^T E of at least 1e-3 (E's entries are
// O(1)), far from the 1e-10 rank threshold at which solve() declares a mechanism and falls back. As
// lambda_min >= det / (lambda_max lambda_mid) >= det / trace^2, det >= 1e-3 trace^2 suffices.
// Constraint k holds direction d[k] at the point x[k] (its patch's mean).
bool supports_well_posed(int n, const Vec2* d, const Vec2* x, double size) {
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d row(d[k].x, d[k].y, cross(x[k], d[k]) / size);
    g += row * row.transpose();
  }
  const double tr = g.trace();
  return g.determinant() >= 1e-3 * tr * tr;
}

// Gaussian elimination with partial pivoting of the augmented dim x (dim + 1) system (dim <= 7).
// Returns false, leaving x unspecified, when a pivot is below 1e-10 of the largest entry (the entries are
// O(1) by the caller's scaling, so that is a system within round-off of singular) or the solution is not
// finite: the caller then takes the rank-revealing route.
bool solve_small(double (&a)[7][8], int dim, double (&x)[7]) {
  double top = 0.0;
  for (int r = 0; r < dim; ++r)
    for (int c = 0; c < dim; ++c) top = std::max(top, std::abs(a[r][c]));
  for (int c = 0; c < dim; ++c) {
    int piv = c;
    for (int r = c + 1; r < dim; ++r)
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    if (!(std::abs(a[piv][c]) > 1e-10 * top)) return false;
    if (piv != c)
      for (int j = c; j <= dim; ++j) std::swap(a[c][j], a[piv][j]);
    for (int r = c + 1; r < dim; ++r) {
      const double f = a[r][c] / a[c][c];
      for (int j = c; j <= dim; ++j) a[r][j] -= f * a[c][j];
    }
  }
  bool finite = true;
  for (int r = dim - 1; r >= 0; --r) {
    double v = a[r][dim];
    for (int j = r + 1; j < dim; ++j) v -= a[r][j] * x[j];
    x[r] = v / a[r][r];
    finite = finite && std::isfinite(x[r]);
  }
  return finite;
}

// rx += sum_j a[j] g[j] and ry += sum_j b[j] g[j] over [0, n): four partial sums each, so that the
// products of one run go side by side in vector registers instead of one chain of dependent additions.
// Inline rather than cloned for AVX2: the runs are short (a contact's few nodes) and many, and a call
// through the clone resolver per run costs more than the wider vectors gain.
inline void dot2(int n, const double* __restrict a, const double* __restrict b, const double* __restrict g,
                 double& rx, double& ry) {
  double x[4] = {0.0, 0.0, 0.0, 0.0}, y[4] = {0.0, 0.0, 0.0, 0.0};
  int j = 0;
  for (; j + 4 <= n; j += 4)
    for (int l = 0; l < 4; ++l) {
      x[l] += a[j + l] * g[j + l];
      y[l] += b[j + l] * g[j + l];
    }
  for (int l = 0; j < n; ++j, ++l) {
    x[l] += a[j] * g[j];
    y[l] += b[j] * g[j];
  }
  rx += (x[0] + x[1]) + (x[2] + x[3]);
  ry += (y[0] + y[1]) + (y[2] + y[3]);
}

}  // namespace

// The supported patches of a load case (a pin holds two directions on one patch) and, for each, the
// pieces of balance()'s constraint block: W(P, Q) = sum_{i in P, j in Q} w_i w_j D_ij (2x2 blocks of the
// boundary flexibility D) and h(P) = sum_{i in P} w_i (D g)_i over the loaded DOFs only, so that
// A_kl = d_k^T W(P_k, P_l) d_l and v_k^T D g = d_k . h(P_k). D is symmetric: row 2i of D is column 2i
// of the flexibility data, contiguous. A patch lists an inner node once per edge it touches, next to each
// other; those entries are merged first.
void BodyModel::support_blocks(const LoadCase& lc, Workspace& ws, SupportBlocks& out) const {
  const std::size_t m = 2 * static_cast<std::size_t>(n_boundary());
  const int n = static_cast<int>(lc.constraints.size());
  int patch[4];
  out.n = 0;
  for (int k = 0; k < n; ++k) {
    const int pk = lc.constraints[k].patch;
    int slot = 0;
    while (slot < out.n && patch[slot] != pk) ++slot;
    if (slot == out.n) patch[out.n++] = pk;
    out.slot[k] = slot;
  }
  std::vector<PatchEntry>& nodes = ws.support_nodes;  // patch a: nodes[begin[a], begin[a + 1])
  nodes.clear();
  int begin[5] = {};
  for (int a = 0; a < out.n; ++a) {
    const Patch& pa = lc.patches[patch[a]];
    for (int q = pa.begin; q < pa.end; ++q) {
      if (static_cast<int>(nodes.size()) > begin[a] && nodes.back().bnode == lc.entries[q].bnode)
        nodes.back().weight += lc.entries[q].weight;
      else
        nodes.push_back(lc.entries[q]);
    }
    begin[a + 1] = static_cast<int>(nodes.size());
  }
  // The pieces of Dbb (~80 kB for 200 elements) read below, asked for first (core/prefetch.hpp): the
  // loaded runs and the supported nodes' columns of each supported node's two rows, the latter merged
  // into runs of consecutive DOFs (a patch's nodes are neighbours) so that each line is asked for once.
  std::vector<int>& runs = ws.support_runs;
  runs.clear();
  for (const PatchEntry& e : nodes) append_to_runs(runs, 2 * e.bnode);
  for (const PatchEntry& ea : nodes) {
    const double* dx = influence_.flexibility(2 * ea.bnode).data();
    for (const double* row : {dx, dx + m})
      for (const std::vector<int>* list : {&ws.loaded_runs, &runs})
        for (std::size_t r = 0; r + 1 < list->size(); r += 2)
          prefetch_range(row + (*list)[r],
                         static_cast<std::size_t>((*list)[r + 1] - (*list)[r]) * sizeof(double));
  }
  for (int a = 0; a < out.n; ++a) {
    for (int qa = begin[a]; qa < begin[a + 1]; ++qa) {
      const PatchEntry ea = nodes[qa];
      const double* dx = influence_.flexibility(2 * ea.bnode).data();
      const double* dy = dx + m;
      double rx = 0.0, ry = 0.0;
      for (std::size_t r = 0; r + 1 < ws.loaded_runs.size(); r += 2) {
        const int j = ws.loaded_runs[r];
        dot2(ws.loaded_runs[r + 1] - j, dx + j, dy + j, ws.gb.data() + j, rx, ry);
      }
      out.h[a][0] += ea.weight * rx;
      out.h[a][1] += ea.weight * ry;
      for (int b = a; b < out.n; ++b) {
        auto& w = out.w[a][b];
        for (int qb = begin[b]; qb < begin[b + 1]; ++qb) {
          const int j = 2 * nodes[qb].bnode;
          const double ww = ea.weight * nodes[qb].weight;
          w[0][0] += ww * dx[j];
          w[0][1] += ww * dx[j + 1];
          w[1][0] += ww * dy[j];
          w[1][1] += ww * dy[j + 1];
        }
      }
    }
  }
}

bool BodyModel::pinned_route_applies(const LoadCase& lc) const {
  const std::size_t n = lc.constraints.size();
  if (lc.inertia || n < 1 || n > 4) return false;
  Vec2 d[4], x[4];
  for (std::size_t k = 0; k < n; ++k) {
    d[k] = lc.constraints[k].direction;
    x[k] = lc.patches[lc.constraints[k].patch].mean;
  }
  return pinned_route_applies(std::span<const Vec2>(d, n), std::span<const Vec2>(x, n));
}

bool BodyModel::pinned_route_applies(std::span<const Vec2> directions, std::span<const Vec2> points) const {
  return has_influence() &&
         supports_well_posed(static_cast<int>(directions.size()), directions.data(), points.data(), size_);
}

bool BodyModel::solve_pinned_forces(const LoadCase& lc, Workspace& ws) const {
  const int n = static_cast<int>(lc.constraints.size());
  const double size = size_;
  if (!pinned_route_applies(lc)) return false;
  const std::size_t m = 2 * static_cast<std::size_t>(n_boundary());
  ws.gb.assign(m, 0.0);
  double tot[3] = {0.0, 0.0, 0.0};
  for (const auto& ld : lc.loads) {
    spread(lc, ld.patch, ld.force, ws.gb);
    tot[0] += ld.force.x;
    tot[1] += ld.force.y;
    tot[2] += cross(lc.patches[ld.patch].mean, ld.force);
  }
  // The loaded boundary nodes as runs of DOFs [begin, end): a contact loads a few consecutive nodes.
  ws.loaded_runs.clear();
  for (std::size_t j = 0; j < m; j += 2) {
    if (ws.gb[j] == 0.0 && ws.gb[j + 1] == 0.0) continue;
    append_to_runs(ws.loaded_runs, static_cast<int>(j));
  }
  SupportBlocks blocks;
  support_blocks(lc, ws, blocks);
  // The saddle-point system of balance(), scaled the same way: rows k < n say that constraint k holds,
  // the last three that loads and reactions are in equilibrium.
  const double kappa = options_.elastic.youngs * options_.elastic.thickness;
  const int dim = n + 3;
  double sys[7][8] = {};  // augmented with the right-hand side in column dim
  for (int k = 0; k < n; ++k) {
    const Vec2 dk = lc.constraints[k].direction;
    const int a = blocks.slot[k];
    sys[k][dim] = -kappa * (dk.x * blocks.h[a][0] + dk.y * blocks.h[a][1]);
    for (int l = 0; l < n; ++l) {
      const Vec2 dl = lc.constraints[l].direction;
      const int b = blocks.slot[l];
      // W(P_b, P_a) = W(P_a, P_b)^T: only a <= b is formed.
      const auto& w = blocks.w[std::min(a, b)][std::max(a, b)];
      const Vec2 x = a <= b ? dk : dl, y = a <= b ? dl : dk;
      sys[k][l] = kappa * (x.x * (w[0][0] * y.x + w[0][1] * y.y) + x.y * (w[1][0] * y.x + w[1][1] * y.y));
    }
    const double row[3] = {dk.x, dk.y, cross(lc.patches[lc.constraints[k].patch].mean, dk) / size};
    for (int c = 0; c < 3; ++c) sys[k][n + c] = sys[n + c][k] = row[c];
  }
  sys[n][dim] = -tot[0];
  sys[n + 1][dim] = -tot[1];
  sys[n + 2][dim] = -tot[2] / size;
  double sol[7];
  if (!solve_small(sys, dim, sol)) return false;
  ws.reactions.assign(n, 0.0);
  for (int k = 0; k < n; ++k) {
    ws.reactions[k] = sol[k];
    spread(lc, lc.constraints[k].patch, sol[k] * lc.constraints[k].direction, ws.gb);
  }
  ws.body = {0.0, 0.0, 0.0};
  ws.rigid = {sol[n] / kappa, sol[n + 1] / kappa, sol[n + 2] / (kappa * size)};
  return true;
}

}  // namespace talus::fem
