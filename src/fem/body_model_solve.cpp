// BodyModel: support reactions, the body-force balance and the element stresses of a load case.
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "fem/body_model.hpp"

namespace talus::fem {

Vec2 BodyModel::body_force(const Workspace& ws) const {
  Vec2 f{};
  for (int p = 0; p < 3; ++p) f += ws.body[p] * Vec2{pattern_totals_[p][0], pattern_totals_[p][1]};
  return f;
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
      const double* cx = influence_.flexibility(2 * b).data();
      const double* cy = influence_.flexibility(2 * b + 1).data();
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
        r += constraint_dot(lc, k, [&](int i) { return influence_.body_flexibility(p)[i]; }) * ws.body[p];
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
  // The DEM's `paper` supports (two pins, or a pin and a roller): the fixed-size route (the breakage screen
  // takes it too, through solve_pinned_forces).
  if (use_influence && solve_pinned_forces(lc, ws)) return SolveStatus::kOk;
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

void BodyModel::stresses_from_influence(Workspace& ws) const {
  influence_.stresses(ws, recovery_);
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
  recovery_.smooth(ws.sxx.data(), ws.syy.data(), ws.sxy.data(), ws.smooth_tmp);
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
