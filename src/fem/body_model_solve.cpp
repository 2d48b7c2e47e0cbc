// BodyModel: boundary parametrisation, patches, support reactions and stress recovery.
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "fem/body_model.hpp"
#include "fem/branchless.hpp"
#include "fem/prefetch.hpp"
#include "fem/simd.hpp"

namespace talus::fem {

// edge_at's rare cases: s (already reduced modulo the perimeter) outside [0, p), fewer than five edges,
// or the last k with arc_[k] <= s outside the window around the proportional guess.
int BodyModel::edge_search(double s) const {
  const double p = perimeter();
  const int nb = n_boundary();
  if (!(s >= 0.0 && s < p)) {
    const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
    return std::clamp(static_cast<int>(it - arc_.begin()) - 1, 0, nb - 1);
  }
  const double* arc = arc_.data();
  int k = std::min(static_cast<int>(s * nodes_per_length_), nb - 1);
  while (k > 0 && arc[k] > s) --k;
  while (k + 1 < nb && arc[k + 1] <= s) ++k;
  return k;
}

double BodyModel::arc_position(Vec2 p) const {
  const std::size_t nc = corners_.size();
  const Corner* corners = corners_.data();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  // The nearest point's arc position, without a branch on which corner's run holds it: every run's
  // candidate is formed and the nearest kept (the first of equals, as "if (d < best)" keeps it).
  KeepSmallest nearest(kNone, 0.0);
  for (std::size_t k = 0; k < nc; ++k) {
    double s;
    const double d2 = run_distance2(corners[k], p, s);
    nearest.offer(d2, s);
  }
  if (!(nearest.key() < kNone)) return 0.0;  // no corners, or no distance below +inf
  return fmod_positive(nearest.value(), perimeter());
}

double BodyModel::arc_position_search(Vec2 p, ArcHint& hint) const {
  const int nc = static_cast<int>(corners_.size());
  const double allowance = 1e-12 * (coordinate_scale_ + std::abs(p.x) + std::abs(p.y));
  double s;
  // The full search, as arc_position(p) (the first of equal distances; NaN never nearest), keeping the
  // second smallest distance of the other runs for the hint.
  constexpr double kNone = std::numeric_limits<double>::infinity();
  double best = kNone, second = kNone, best_s = 0.0;
  int run = -1;
  for (int k = 0; k < nc; ++k) {
    const double d2 = run_distance2(corners_[k], p, s);
    if (d2 < best) {
      second = best;
      best = d2, best_s = s, run = k;
    } else if (d2 < second) {
      second = d2;
    }
  }
  hint.at = p;
  hint.run = run;
  hint.clearance = std::sqrt(second) - allowance;
  if (!(best < kNone)) {
    hint.run = -1;
    return 0.0;
  }
  return fmod_positive(best_s, perimeter());
}

void BodyModel::prefetch_arcs() const {
  prefetch_range(corners_.data(), corners_.size() * sizeof(Corner));
  prefetch_range(arc_.data(), arc_.size() * sizeof(double));
}

void BodyModel::prefetch_boundary() const {
  prefetch_arcs();
  prefetch_range(boundary_xy_.data(), boundary_xy_.size() * sizeof(Vec2));
}

void BodyModel::prefetch_fields() const {
  // Each vector's bounds may straddle two lines: prefetch_range asks for both.
  auto ask = [](const auto& field) { prefetch_range(&field, sizeof(field)); };
  ask(mesh_.elements);
  ask(mesh_.boundary);
  ask(arc_);
  ask(boundary_xy_);
  ask(corners_);
  ask(bound_node_);
}

Vec2 BodyModel::body_force(const Workspace& ws) const {
  Vec2 f{};
  for (int p = 0; p < 3; ++p) f += ws.body[p] * Vec2{pattern_totals_[p][0], pattern_totals_[p][1]};
  return f;
}

Vec2 BodyModel::boundary_point(double s) const {
  const int k = edge_at(s);
  const double p = perimeter();
  double local = fmod_positive(s, p);
  if (local < 0.0) local += p;
  const double xi = clamp01((local - arc_[k]) / (arc_[k + 1] - arc_[k]));
  const Vec2 a = boundary_xy_[k];
  const Vec2 b = boundary_xy_[(k + 1) % n_boundary()];
  return a + xi * (b - a);
}

Vec2 BodyModel::boundary_tangent(double s) const {
  const int k = edge_at(s);
  const Vec2 a = boundary_xy_[k];
  const Vec2 b = boundary_xy_[(k + 1) % n_boundary()];
  return normalized(b - a);
}

int BodyModel::add_node_patch(LoadCase& lc, int bnode) const {
  const int begin = static_cast<int>(lc.entries.size());
  lc.entries.push_back({bnode, 1.0});
  lc.patches.push_back({begin, begin + 1, boundary_xy_[bnode]});
  return static_cast<int>(lc.patches.size()) - 1;
}

int BodyModel::add_arc_patch(LoadCase& lc, double s0, double s1) const {
  const int begin = static_cast<int>(lc.entries.size());
  for_each_arc_weight(s0, s1, [&lc](int bnode, double w) { lc.entries.push_back({bnode, w}); });
  Vec2 mean{};
  for (int i = begin; i < static_cast<int>(lc.entries.size()); ++i)
    mean += lc.entries[i].weight * boundary_xy_[lc.entries[i].bnode];
  lc.patches.push_back({begin, static_cast<int>(lc.entries.size()), mean});
  return static_cast<int>(lc.patches.size()) - 1;
}

Eigen::VectorXd BodyModel::full_load(const Workspace& ws) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2 * n_nodes());
  for (int j = 0; j < 2 * n_boundary(); ++j) g[2 * mesh_.boundary[j / 2] + j % 2] += ws.gb[j];
  for (int p = 0; p < 3; ++p)
    if (ws.body[p] != 0.0)
      for (int d = 0; d < 2 * n_nodes(); ++d) g[d] += ws.body[p] * patterns_[p][d];
  return g;
}

Eigen::VectorXd BodyModel::nodal_forces(const Workspace& ws) const {
  return full_load(ws);
}

Eigen::VectorXd BodyModel::internal_forces(const Eigen::VectorXd& u) const {
  return (*stiffness_) * u;
}

namespace {

// v_k . field, with v_k the boundary vector of constraint k (its patch weights times its direction).
template <class Field>
double constraint_dot(const LoadCase& lc, int k, const Field& field) {
  const auto& con = lc.constraints[k];
  const Patch& pa = lc.patches[con.patch];
  double s = 0.0;
  for (int i = pa.begin; i < pa.end; ++i) {
    const int b = lc.entries[i].bnode;
    s += lc.entries[i].weight * (con.direction.x * field(2 * b) + con.direction.y * field(2 * b + 1));
  }
  return s;
}

}  // namespace

void BodyModel::constraint_block_influence(const LoadCase& lc, Workspace& ws, double kappa) const {
  // D is symmetric, so v_k^T D x = (D v_k)^T x: form w_k = D v_k from a few contiguous columns of Dbb,
  // then every entry of A and of the right-hand side is a short dot product. Only the rows of w_k that
  // those products read are formed: the constraints' patch DOFs (for A) and the loaded DOFs (for
  // w_k . g, whose other terms are exact zeros). Each formed row gets the same operations in the same
  // order as a full w_k would, so the result does not change.
  const int n = static_cast<int>(lc.constraints.size());
  const std::size_t m = 2 * static_cast<std::size_t>(n_boundary());
  ws.loaded.clear();
  ws.rows.assign(m, 0);
  for (std::size_t j = 0; j < m; ++j)
    if (ws.gb[j] != 0.0) ws.loaded.push_back(static_cast<int>(j)), ws.rows[j] = 1;
  for (const auto& c : lc.constraints)
    for (int q = lc.patches[c.patch].begin; q < lc.patches[c.patch].end; ++q)
      ws.rows[2 * lc.entries[q].bnode] = ws.rows[2 * lc.entries[q].bnode + 1] = 1;
  ws.row_list.clear();
  for (std::size_t i = 0; i < m; ++i)
    if (ws.rows[i]) ws.row_list.push_back(static_cast<int>(i));
  ws.wk.assign(n * m, 0.0);
  for (int k = 0; k < n; ++k) {
    const auto& ck = lc.constraints[k];
    const Patch& pk = lc.patches[ck.patch];
    double* w = &ws.wk[k * m];
    for (int q = pk.begin; q < pk.end; ++q) {
      const int b = lc.entries[q].bnode;
      const double wx = lc.entries[q].weight * ck.direction.x, wy = lc.entries[q].weight * ck.direction.y;
      const double* cx = &dbb_[static_cast<std::size_t>(2 * b) * m];
      const double* cy = &dbb_[static_cast<std::size_t>(2 * b + 1) * m];
      for (int i : ws.row_list) w[i] += wx * cx[i] + wy * cy[i];
    }
  }
  for (int k = 0; k < n; ++k) {
    const double* w = &ws.wk[k * m];
    for (int l = 0; l < n; ++l) ws.sys(l, k) = kappa * constraint_dot(lc, l, [&](int i) { return w[i]; });
    double r = 0.0;
    for (int j : ws.loaded) r += w[j] * ws.gb[j];
    for (int p = 0; p < 3; ++p)  // body patterns: v_k^T D_body c
      if (ws.body[p] != 0.0)
        r += constraint_dot(lc, k, [&](int i) { return dbody_[static_cast<std::size_t>(p) * m + i]; }) *
             ws.body[p];
    ws.rhs[k] = -kappa * r;
  }
}

void BodyModel::constraint_block_direct(const LoadCase& lc, Workspace& ws, double kappa) const {
  // One back-substitution per constraint (u_l = K0^-1 v_l) and one for the loads.
  const int n = static_cast<int>(lc.constraints.size());
  ws.cols.resize(n + 1);
  Workspace unit;
  unit.body = {0.0, 0.0, 0.0};
  for (int l = 0; l <= n; ++l) {
    if (l < n) {
      unit.gb.assign(2 * n_boundary(), 0.0);
      spread(lc, lc.constraints[l].patch, lc.constraints[l].direction, unit.gb);
    }
    solve_reduced(full_load(l < n ? unit : ws), ws.cols[l]);
  }
  for (int l = 0; l <= n; ++l) {
    const Eigen::VectorXd& ul = ws.cols[l];
    auto field = [&](int i) { return ul[2 * mesh_.boundary[i / 2] + i % 2]; };
    for (int k = 0; k < n; ++k)
      (l < n ? ws.sys(k, l) : ws.rhs[k]) = (l < n ? kappa : -kappa) * constraint_dot(lc, k, field);
  }
}

SolveStatus BodyModel::balance(const LoadCase& lc, Workspace& ws, bool use_influence) const {
  // The DEM's `paper` supports (two pins, or a pin and a roller): the fixed-size route, which the breakage
  // screen shares (estimate_boundary_forces).
  if (use_influence && solve_supports_small(lc, ws)) return SolveStatus::kOk;
  ws.gb.assign(2 * n_boundary(), 0.0);
  ws.body = {0.0, 0.0, 0.0};
  ws.rigid = {0.0, 0.0, 0.0};
  double tot[3] = {0.0, 0.0, 0.0};  // net force (N) and moment about the origin (N m) of the loads
  double scale = 0.0;               // sum of |F|, N: the yardstick for "balanced"
  for (const auto& ld : lc.loads) {
    spread(lc, ld.patch, ld.force, ws.gb);
    tot[0] += ld.force.x;
    tot[1] += ld.force.y;
    tot[2] += cross(lc.patches[ld.patch].mean, ld.force);
    scale += length(ld.force);
  }
  const double size = size_;
  if (lc.inertia) {  // body-force coefficients that cancel the net force and moment exactly
    Eigen::Matrix3d m;
    for (int p = 0; p < 3; ++p)
      for (int c = 0; c < 3; ++c) m(c, p) = pattern_totals_[p][c];
    const Eigen::Vector3d c = m.partialPivLu().solve(-Eigen::Vector3d(tot[0], tot[1], tot[2]));
    ws.body = {c[0], c[1], c[2]};
    for (int k = 0; k < 3; ++k)
      for (int p = 0; p < 3; ++p) tot[k] += ws.body[p] * pattern_totals_[p][k];
  }
  const int n = static_cast<int>(lc.constraints.size());
  ws.reactions.assign(n, 0.0);
  if (n == 0) {
    const bool balanced =
        std::hypot(tot[0], tot[1]) <= 1e-9 * scale && std::abs(tot[2]) <= 1e-9 * scale * size;
    return balanced || scale == 0.0 ? SolveStatus::kOk : SolveStatus::kUnbalanced;
  }
  // Saddle-point system for the reactions r (along each constraint direction) and the rigid motion alpha:
  //   [kappa A   E ] [r          ]   [-kappa v^T D g]      A_kl = v_k^T D v_l, D = K0^-1 on the boundary,
  //   [E^T       0 ] [kappa alpha] = [-T            ]      E_k = (e_x, e_y, (x_k x e)/L)
  // scaled by kappa = E t and L = sqrt(area) so every block is O(1) (rank detection needs that).
  const double kappa = options_.elastic.youngs * options_.elastic.thickness;
  ws.sys.setZero(n + 3, n + 3);
  ws.rhs.setZero(n + 3);
  if (use_influence)
    constraint_block_influence(lc, ws, kappa);
  else
    constraint_block_direct(lc, ws, kappa);
  for (int k = 0; k < n; ++k) {
    const auto& ck = lc.constraints[k];
    const double row[3] = {ck.direction.x, ck.direction.y,
                           cross(lc.patches[ck.patch].mean, ck.direction) / size};
    for (int c = 0; c < 3; ++c) ws.sys(k, n + c) = ws.sys(n + c, k) = row[c];
  }
  ws.rhs[n] = -tot[0];
  ws.rhs[n + 1] = -tot[1];
  ws.rhs[n + 2] = -tot[2] / size;
  ws.lu.compute(ws.sys);  // reuses the workspace's storage when the size repeats
  ws.lu.setThreshold(1e-10);
  if (ws.lu.rank() < n + 3) return SolveStatus::kMechanism;
  ws.sol = ws.lu.solve(ws.rhs);
  for (int k = 0; k < n; ++k) {
    ws.reactions[k] = ws.sol[k];
    spread(lc, lc.constraints[k].patch, ws.sol[k] * lc.constraints[k].direction, ws.gb);
  }
  ws.rigid = {ws.sol[n] / kappa, ws.sol[n + 1] / kappa, ws.sol[n + 2] / (kappa * size)};
  return SolveStatus::kOk;
}

SolveStatus BodyModel::solve_forces(const LoadCase& lc, Workspace& ws, SolvePath path) const {
  const bool influence = path == SolvePath::kInfluence || (path == SolvePath::kAuto && has_influence());
  return balance(lc, ws, influence && has_influence());
}

namespace {

// sigma += f * column, for the three stress components at once. Cloned for AVX2 (4 doubles and FMA per
// instruction) with a plain SSE2 fallback, chosen at load time: the hot loop of every DEM check.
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

}  // namespace

namespace {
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
// Element stresses from nodal displacements: strain from the shape-function gradients, then the isotropic
// D. The same arithmetic as (D B)_e u_e up to rounding.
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

void BodyModel::stresses_from_influence(Workspace& ws) const {
  const int ne = n_elements();
  if (!u_.empty() || !u_float_.empty()) {
    // u = sum_j g_j U_j over the loaded boundary DOFs (+ body patterns), then sigma_e = (D B)_e u_e.
    const int nd = 2 * n_nodes();
    ws.uacc.assign(nd, 0.0);
    double* u = ws.uacc.data();
    // Boundary node k's two DOF columns are adjacent: one pass over both (the columns stream from memory).
    // While one node's columns are summed, the next loaded node's are asked for (fem/prefetch.hpp): each
    // pair is a separate ~2 kB stretch of a model that is usually in main memory.
    const std::size_t m = ws.gb.size();
    auto loaded = [&](std::size_t k) { return ws.gb[k] != 0.0 || ws.gb[k + 1] != 0.0; };
    auto next_loaded = [&](std::size_t k) {
      while (k + 1 < m && !loaded(k)) k += 2;
      return k;
    };
    const std::size_t bytes =
        2 * static_cast<std::size_t>(nd) * (u_float_.empty() ? sizeof(double) : sizeof(float));
    auto columns = [&](std::size_t k) -> const void* {
      return u_float_.empty() ? static_cast<const void*>(&u_[k * nd])
                              : static_cast<const void*>(&u_float_[k * nd]);
    };
    std::size_t k = next_loaded(0);
    if (k + 1 < m) prefetch_range(columns(k), bytes);
    while (k + 1 < m) {
      const std::size_t next = next_loaded(k + 2);
      if (next + 1 < m) prefetch_range(columns(next), bytes);
      const double fx = ws.gb[k], fy = ws.gb[k + 1];
      if (!u_float_.empty())
        axpy2f(nd, &u_float_[k * nd], fx, fy, u);
      else
        axpy2d(nd, &u_[k * nd], fx, fy, u);
      k = next;
    }
    for (std::size_t p = 0; p < 3; ++p)
      if (ws.body[p] != 0.0) axpyd(nd, &u_body_[p * nd], ws.body[p], u);
    ws.sxx.resize(ne);
    ws.syy.resize(ne);
    ws.sxy.resize(ne);
    recover(ne, gx_.data(), gy_.data(), dof_.data(), u, d11_, d12_, d33_, ws.sxx.data(), ws.syy.data(),
            ws.sxy.data());
    smooth_stresses(ws.sxx.data(), ws.syy.data(), ws.sxy.data(), ws.smooth_tmp);
    return;
  }
  const std::size_t len = 3 * static_cast<std::size_t>(ne);
  ws.sxx.assign(ne, 0.0);
  ws.syy.assign(ne, 0.0);
  ws.sxy.assign(ne, 0.0);
  // sigma = S g: one AXPY per loaded boundary DOF (a contact touches 2-4 nodes, so ~10 % of the columns).
  const bool single = !s_float_.empty();
  for (std::size_t j = 0; j < ws.gb.size(); ++j) {
    if (ws.gb[j] == 0.0) continue;
    if (single)
      axpy3f(ne, &s_float_[j * len], ws.gb[j], ws.sxx.data(), ws.syy.data(), ws.sxy.data());
    else
      axpy3(ne, &s_[j * len], ws.gb[j], ws.sxx.data(), ws.syy.data(), ws.sxy.data());
  }
  for (std::size_t p = 0; p < 3; ++p)
    if (ws.body[p] != 0.0)
      axpy3(ne, &s_body_[p * len], ws.body[p], ws.sxx.data(), ws.syy.data(), ws.sxy.data());
}

void BodyModel::stresses_from_displacement(Workspace& ws) const {
  const int ne = n_elements();
  ws.sxx.assign(ne, 0.0);
  ws.syy.assign(ne, 0.0);
  ws.sxy.assign(ne, 0.0);
  for (int e = 0; e < ne; ++e) {
    const auto& tri = mesh_.elements[e];
    double s[3] = {0.0, 0.0, 0.0};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 6; ++c) s[r] += db_[e][r][c] * ws.u[2 * tri[c / 2] + c % 2];
    ws.sxx[e] = s[0];
    ws.syy[e] = s[1];
    ws.sxy[e] = s[2];
  }
  smooth_stresses(ws.sxx.data(), ws.syy.data(), ws.sxy.data(), ws.smooth_tmp);
}

SolveStatus BodyModel::solve(const LoadCase& lc, Workspace& ws, SolvePath path) const {
  const bool influence = has_influence() && path != SolvePath::kDirect;
  const SolveStatus st = balance(lc, ws, influence);
  if (st != SolveStatus::kOk) return st;
  if (influence) {
    stresses_from_influence(ws);
    return st;
  }
  solve_reduced(full_load(ws), ws.u);
  for (int i = 0; i < n_nodes(); ++i) {  // add the rigid motion so that the supports hold
    ws.u[2 * i] += ws.rigid[0] - ws.rigid[2] * mesh_.nodes[i].y;
    ws.u[2 * i + 1] += ws.rigid[1] + ws.rigid[2] * mesh_.nodes[i].x;
  }
  stresses_from_displacement(ws);
  return st;
}

}  // namespace talus::fem
