// BodyModel: the breakage screen's data (bounds of the stress a unit boundary force can cause) and its
// cheap estimate of the boundary forces of a load case (screen/screen.hpp uses both).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "fem/body_model.hpp"
#include "fem/prefetch.hpp"

namespace talus::fem {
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
// of dbb_, contiguous. A patch lists an inner node once per edge it touches, next to each other; those
// entries are merged first.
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
  // The pieces of Dbb (~80 kB for 200 elements) read below, asked for first (fem/prefetch.hpp): the
  // loaded runs and the supported nodes' columns of each supported node's two rows, the latter merged
  // into runs of consecutive DOFs (a patch's nodes are neighbours) so that each line is asked for once.
  std::vector<int>& runs = ws.support_runs;
  runs.clear();
  for (const PatchEntry& e : nodes) append_to_runs(runs, 2 * e.bnode);
  for (const PatchEntry& ea : nodes) {
    const double* dx = &dbb_[static_cast<std::size_t>(2 * ea.bnode) * m];
    for (const double* row : {dx, dx + m})
      for (const std::vector<int>* list : {&ws.loaded_runs, &runs})
        for (std::size_t r = 0; r + 1 < list->size(); r += 2)
          prefetch_range(row + (*list)[r],
                         static_cast<std::size_t>((*list)[r + 1] - (*list)[r]) * sizeof(double));
  }
  for (int a = 0; a < out.n; ++a) {
    for (int qa = begin[a]; qa < begin[a + 1]; ++qa) {
      const PatchEntry ea = nodes[qa];
      const double* dx = &dbb_[static_cast<std::size_t>(2 * ea.bnode) * m];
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

void BodyModel::build_screen_bounds() {
  // Inertia relief: a unit force at boundary DOF j plus the body-force patterns whose coefficients cancel
  // its net force and moment, as balance() computes them for a load case with inertia. Called while the
  // double-precision stress influence s_ (with the three held DOFs) and s_body_ are still there.
  const int nb = n_boundary(), ne = n_elements();
  const std::size_t len = 3 * static_cast<std::size_t>(ne);
  Eigen::Matrix3d m;
  for (int p = 0; p < 3; ++p)
    for (int c = 0; c < 3; ++c) m(c, p) = pattern_totals_[p][c];
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu = m.partialPivLu();
  std::vector<double> col(2 * len);
  const std::size_t nbs = static_cast<std::size_t>(nb);
  bound_.assign(nbs * ne, 0);
  bound_scale_.assign(nb, 0.0);
  bound_node_.assign(nb, 0.0);
  std::vector<double> exact(ne);
  for (int k = 0; k < nb; ++k) {
    const Vec2 x = mesh_.nodes[mesh_.boundary[k]];
    for (int d = 0; d < 2; ++d) {
      const Vec2 f = d == 0 ? Vec2{1.0, 0.0} : Vec2{0.0, 1.0};
      const Eigen::Vector3d c = lu.solve(-Eigen::Vector3d(f.x, f.y, cross(x, f)));
      const double* s = &s_[static_cast<std::size_t>(2 * k + d) * len];
      for (std::size_t i = 0; i < len; ++i)
        col[d * len + i] = s[i] + c[0] * s_body_[i] + c[1] * s_body_[len + i] + c[2] * s_body_[2 * len + i];
    }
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
    std::uint16_t* column = &bound_[static_cast<std::size_t>(k) * ne];
    for (int e = 0; e < ne; ++e) {
      double q = std::min(std::ceil(exact[e] / scale), kLevels);
      if (!(q >= 0.0)) q = kLevels;  // NaN: no bound (the screen then gives up on this element)
      while (q < kLevels && q * scale < exact[e]) q += 1.0;
      column[e] = static_cast<std::uint16_t>(q);
      bound_node_[k] = std::max(bound_node_[k], q * scale);
    }
    bound_scale_[k] = scale;
  }
}

double BodyModel::equilibrated_flexibility_bound() const {
  // P D P with P the orthogonal projector onto the self-equilibrated nodal force vectors (orthogonal to
  // the rigid motions: the two translations and the rotation (-y, x) at each boundary node), then its
  // largest eigenvalue. The symmetric eigensolver is backward stable (error ~ eps |PDP|_2), so 1e-10
  // |PDP|_F on top covers it and the rounding of forming P D P many times over.
  if (dbb_.empty()) return 0.0;
  const int m = 2 * n_boundary();
  Eigen::MatrixXd rigid = Eigen::MatrixXd::Zero(m, 3);
  for (int k = 0; k < n_boundary(); ++k) {
    rigid(2 * k, 0) = 1.0;
    rigid(2 * k + 1, 1) = 1.0;
    rigid(2 * k, 2) = -boundary_xy_[k].y;
    rigid(2 * k + 1, 2) = boundary_xy_[k].x;
  }
  const Eigen::MatrixXd q = rigid.householderQr().householderQ() * Eigen::MatrixXd::Identity(m, 3);
  const Eigen::Map<const Eigen::MatrixXd> d(dbb_.data(), m, m);
  const Eigen::MatrixXd dq = d * q;
  // P D P = D - Q (Q^T D) - (D Q) Q^T + Q (Q^T D Q) Q^T, with D symmetrised (it is, up to rounding).
  Eigen::MatrixXd pdp = 0.5 * (d + d.transpose());
  pdp -= q * dq.transpose() + dq * q.transpose();
  pdp += q * (q.transpose() * dq) * q.transpose();
  pdp = 0.5 * (pdp + pdp.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(pdp, Eigen::EigenvaluesOnly);
  return std::max(eig.eigenvalues().maxCoeff(), 0.0) + 1e-10 * pdp.norm();
}

void BodyModel::boundary_displacements(const std::vector<double>& f, std::vector<double>& u) const {
  const std::size_t m = 2 * static_cast<std::size_t>(n_boundary());
  u.assign(m, 0.0);
  // D is symmetric: column j of D (what f_j contributes) is row j of dbb_, contiguous.
  for (std::size_t j = 0; j < m; ++j) {
    if (f[j] == 0.0) continue;
    const double* row = &dbb_[j * m];
    for (std::size_t i = 0; i < m; ++i) u[i] += f[j] * row[i];
  }
}

bool BodyModel::pinned_route_applies(const LoadCase& lc) const {
  const std::size_t n = lc.constraints.size();
  if (dbb_.empty() || lc.inertia || n < 1 || n > 4) return false;
  Vec2 d[4], x[4];
  for (std::size_t k = 0; k < n; ++k) {
    d[k] = lc.constraints[k].direction;
    x[k] = lc.patches[lc.constraints[k].patch].mean;
  }
  return supports_well_posed(static_cast<int>(n), d, x, size_);
}

bool BodyModel::two_pin_route_applies(Vec2 m1, Vec2 m2) const {
  const Vec2 d[4] = {{1.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}, {0.0, 1.0}};
  const Vec2 x[4] = {m1, m1, m2, m2};
  return !dbb_.empty() && supports_well_posed(4, d, x, size_);
}

bool BodyModel::estimate_boundary_forces(const LoadCase& lc, Workspace& ws) const {
  if (dbb_.empty()) return false;
  if (!lc.inertia) return solve_supports_small(lc, ws);
  if (!lc.constraints.empty()) return false;
  // The loads alone: the body force that balances them is implied by the inertia-relief bounds.
  ws.gb.assign(2 * static_cast<std::size_t>(n_boundary()), 0.0);
  for (const auto& ld : lc.loads) spread(lc, ld.patch, ld.force, ws.gb);
  return true;
}

bool BodyModel::solve_supports_small(const LoadCase& lc, Workspace& ws) const {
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
