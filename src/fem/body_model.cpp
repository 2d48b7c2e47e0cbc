#include "fem/body_model.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace talus::fem {

struct BodyModel::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
};

namespace {

// The CST's element matrix t A B^T D B, entry by entry into the global DOFs.
template <class Add>
void add_cst_stiffness(const std::array<int, 3>& tri, const CstGeometry& geo, const Mat3& dmat, double t,
                       Add& add) {
  const Mat6 k = local_stiffness(geo, dmat, t);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) add(2 * tri[r / 2] + r % 2, 2 * tri[c / 2] + c % 2, k[r][c]);
}

// An edge's smoothing domain (ES-FEM): a third of each of its triangles, its area A_k, and the smoothed
// shape-function gradients of its (up to four) nodes, sum_tri (A/3) grad N / sum_tri (A/3).
struct SmoothingDomain {
  std::array<int, 4> node{};
  std::array<double, 4> gx{}, gy{};  // 1/m
  int nk = 0;
  double area = 0.0;  // m^2
};

SmoothingDomain smoothing_domain(const Mesh& mesh, const std::vector<CstGeometry>& geo,
                                 const MeshEdge& edge) {
  SmoothingDomain d;
  const int tris[2] = {edge.e0, edge.e1};
  for (const int e : tris)
    if (e >= 0) d.area += geo[e].area / 3.0;
  for (const int e : tris) {
    if (e < 0) continue;
    const double w = geo[e].area / 3.0 / d.area;
    for (int c = 0; c < 3; ++c) {
      const int n = mesh.elements[e][c];
      int slot = 0;
      while (slot < d.nk && d.node[slot] != n) ++slot;
      if (slot == d.nk) d.node[d.nk++] = n;
      d.gx[slot] += w * geo[e].dndx[c];
      d.gy[slot] += w * geo[e].dndy[c];
    }
  }
  return d;
}

// The domain's matrix t A_k B_k^T D B_k, B_k's node columns [[gx, 0], [0, gy], [gy, gx]].
template <class Add>
void add_domain_stiffness(const SmoothingDomain& d, const Mat3& dmat, double t, Add& add) {
  for (int r = 0; r < d.nk; ++r) {
    const double br[2][3] = {{d.gx[r], 0.0, d.gy[r]}, {0.0, d.gy[r], d.gx[r]}};
    for (int c = 0; c < d.nk; ++c) {
      const double bc[2][3] = {{d.gx[c], 0.0, d.gy[c]}, {0.0, d.gy[c], d.gx[c]}};
      for (int dr = 0; dr < 2; ++dr)
        for (int dc = 0; dc < 2; ++dc) {
          double v = 0.0;
          for (int p = 0; p < 3; ++p)
            for (int q = 0; q < 3; ++q) v += br[dr][p] * dmat[p][q] * bc[dc][q];
          add(2 * d.node[r] + dr, 2 * d.node[c] + dc, t * d.area * v);
        }
    }
  }
}

}  // namespace

BodyModel::BodyModel(std::span<const Vec2> polygon, const BodyModelOptions& options) : options_(options) {
  if (!(options.elastic.youngs > 0.0) || !(options.elastic.poisson > -1.0 && options.elastic.poisson < 0.5) ||
      !(options.elastic.thickness > 0.0))
    throw std::invalid_argument("elastic constants out of range");
  mesh_ = mesh_convex_polygon(polygon, options.mesh);
  const int ne = n_elements();
  centroids_.resize(ne);
  areas_.resize(ne);
  strength_.assign(ne, 1.0);
  for (int e = 0; e < ne; ++e) {
    const auto& t = mesh_.elements[e];
    const Vec2 p0 = mesh_.nodes[t[0]], p1 = mesh_.nodes[t[1]], p2 = mesh_.nodes[t[2]];
    centroids_[e] = (p0 + p1 + p2) / 3.0;
    areas_[e] = 0.5 * cross(p1 - p0, p2 - p0);
    total_area_ += areas_[e];
    if (mesh_.zone[e] >= 0) strength_[e] = options.mesh.zones[mesh_.zone[e]].strength_factor;
  }
  size_ = std::sqrt(total_area_);
  inv_strength_.resize(ne);
  for (int e = 0; e < ne; ++e) inv_strength_[e] = 1.0 / strength_[e];
  const int nb = n_boundary();
  bnode_of_node_.assign(n_nodes(), -1);
  arc_.assign(nb + 1, 0.0);
  boundary_xy_.resize(nb);
  for (int k = 0; k < nb; ++k) {
    bnode_of_node_[mesh_.boundary[k]] = k;
    boundary_xy_[k] = mesh_.nodes[mesh_.boundary[k]];
    const Vec2 b = mesh_.nodes[mesh_.boundary[(k + 1) % nb]];
    arc_[k + 1] = arc_[k] + length(b - boundary_xy_[k]);
  }
  nodes_per_length_ = nb / perimeter();
  // Corners: the outline between two consecutive corners is one straight run of boundary edges, so the
  // arc length of a point is that of the corner plus its distance along the run.
  const Polygon ccw = make_ccw(Polygon(polygon.begin(), polygon.end()));
  for (const Vec2 v : ccw)
    for (int k = 0; k < nb; ++k)
      if (boundary_xy_[k] == v) {
        corners_.push_back({v, {}, 0.0, arc_[k], 0.0});
        break;
      }
  if (corners_.size() != ccw.size()) throw std::runtime_error("mesh lost a corner of the body");
  const std::size_t nc = corners_.size();
  for (std::size_t k = 0; k < nc; ++k) {
    Corner& c = corners_[k];
    c.edge = corners_[(k + 1) % nc].at - c.at;
    c.length2 = length_squared(c.edge);
    c.run = (k + 1 < nc ? corners_[k + 1].arc : corners_[0].arc + perimeter()) - c.arc;
    coordinate_scale_ = std::max(coordinate_scale_, std::abs(c.at.x) + std::abs(c.at.y));
  }
  coordinate_scale_ += perimeter();
  build_matrices();
  build_smoothing();
  if (options.stress_influence) build_influence();
}

void BodyModel::build_smoothing() {
  smooth_ptr_.clear();
  smooth_idx_.clear();
  smooth_w_.clear();
  if (options_.stress_recovery == StressRecovery::kCompatible) return;
  const int ne = n_elements();
  // Per element: its three edges' neighbour (or -1), in the edges' sorted order.
  std::vector<std::array<int, 3>> nbr(ne, {-1, -1, -1});
  std::vector<int> fill(ne, 0);
  for (const MeshEdge& edge : mesh_edges(mesh_)) {
    nbr[edge.e0][fill[edge.e0]++] = edge.e1;
    if (edge.e1 >= 0) nbr[edge.e1][fill[edge.e1]++] = edge.e0;
  }
  smooth_ptr_.push_back(0);
  for (int e = 0; e < ne; ++e) {
    // Edge domain k: eps_k = (A_e eps_e + A_n eps_n) / (A_e + A_n), domain area A_k = (A_e + A_n) / 3.
    double we[3], wn[3], ak[3], asum = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int n = nbr[e][k];
      const double tot = areas_[e] + (n >= 0 ? areas_[n] : 0.0);
      we[k] = areas_[e] / tot;
      wn[k] = n >= 0 ? areas_[n] / tot : 0.0;
      ak[k] = tot / 3.0;
      asum += ak[k];
    }
    double self = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double c = options_.stress_recovery == StressRecovery::kEdgeMean ? 1.0 / 3.0 : ak[k] / asum;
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

void BodyModel::smooth_stresses(double* sxx, double* syy, double* sxy, std::vector<double>& tmp) const {
  if (smooth_ptr_.empty()) return;
  const int ne = n_elements();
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

void BodyModel::build_matrices() {
  // 1. The three rigid-body DOFs held in K0, and the reduced numbering of the others.
  const int nr = hold_rigid_body_dofs();
  // 2. Element geometry, D B, and the check's compact per-element data.
  const Mat3 dmat = constitutive(options_.elastic);
  const std::vector<CstGeometry> geo = build_element_data(dmat);
  // 3. Assembly of the full K and of K0 (the held DOFs' rows and columns left out), from the CST's
  //    element matrices or the smoothing domains of the edges.
  const double t = options_.elastic.thickness;
  std::vector<Eigen::Triplet<double>> full, red;
  auto add = [&](int gr, int gc, double v) {
    full.emplace_back(gr, gc, v);
    if (reduced_[gr] >= 0 && reduced_[gc] >= 0) red.emplace_back(reduced_[gr], reduced_[gc], v);
  };
  if (!options_.edge_smoothing) {
    for (int e = 0; e < n_elements(); ++e) add_cst_stiffness(mesh_.elements[e], geo[e], dmat, t, add);
  } else {
    for (const MeshEdge& edge : mesh_edges(mesh_))
      add_domain_stiffness(smoothing_domain(mesh_, geo, edge), dmat, t, add);
  }
  // 4. K kept for checks; K0 factorised once.
  const int nn = n_nodes();
  auto kfull = std::make_shared<Eigen::SparseMatrix<double>>(2 * nn, 2 * nn);
  kfull->setFromTriplets(full.begin(), full.end());
  stiffness_ = kfull;
  Eigen::SparseMatrix<double> kred(nr, nr);
  kred.setFromTriplets(red.begin(), red.end());
  auto factor = std::make_shared<Factor>();
  factor->ldlt.compute(kred);
  if (factor->ldlt.info() != Eigen::Success) throw std::runtime_error("stiffness factorisation failed");
  factor_ = factor;
  build_patterns();
}

int BodyModel::hold_rigid_body_dofs() {
  const int nn = n_nodes();
  const int nb = n_boundary();
  // Both DOFs at boundary node a, and at the boundary node b farthest from a the component most nearly
  // perpendicular to a-b (so that it stops the rotation about a well).
  int ia = 0, ib = 1;
  double far = -1.0;
  for (int i = 0; i < nb; ++i)
    for (int j = i + 1; j < nb; ++j) {
      const double d = length_squared(mesh_.nodes[mesh_.boundary[i]] - mesh_.nodes[mesh_.boundary[j]]);
      if (d > far) far = d, ia = i, ib = j;
    }
  const int na = mesh_.boundary[ia], nbn = mesh_.boundary[ib];
  const Vec2 ab = mesh_.nodes[nbn] - mesh_.nodes[na];
  fixed_dofs_ = {2 * na, 2 * na + 1, 2 * nbn + (std::abs(ab.x) >= std::abs(ab.y) ? 1 : 0)};
  reduced_.assign(2 * nn, 0);
  for (int d : fixed_dofs_) reduced_[d] = -1;
  int nr = 0;
  for (int d = 0; d < 2 * nn; ++d)
    if (reduced_[d] == 0) reduced_[d] = nr++;
  return nr;
}

std::vector<CstGeometry> BodyModel::build_element_data(const Mat3& dmat) {
  const int ne = n_elements();
  std::vector<CstGeometry> geo(ne);
  db_.resize(ne);
  gx_.resize(3 * mesh_.elements.size());
  gy_.resize(3 * mesh_.elements.size());
  dof_.resize(3 * mesh_.elements.size());
  d11_ = dmat[0][0], d12_ = dmat[0][1], d33_ = dmat[2][2];
  for (int e = 0; e < ne; ++e) {
    const auto& tri = mesh_.elements[e];
    geo[e] = cst_geometry(mesh_.nodes[tri[0]], mesh_.nodes[tri[1]], mesh_.nodes[tri[2]]);
    db_[e] = stress_displacement(dmat, strain_displacement(geo[e]));
    for (int i = 0; i < 3; ++i) {
      gx_[3 * e + i] = geo[e].dndx[i];
      gy_[3 * e + i] = geo[e].dndy[i];
      dof_[3 * e + i] = 2 * tri[i];
    }
  }
  return geo;
}

void BodyModel::build_patterns() {
  const int nn = n_nodes();
  // Body-force patterns: consistent nodal forces of a unit body force per area in x, in y, and of the
  // rotational field z x (r - c) about the centroid c; for a linear field on a CST the consistent force
  // at node i is A/12 (2 b_i + b_j + b_k).
  Vec2 c{};
  for (int e = 0; e < n_elements(); ++e) c += areas_[e] * centroids_[e];
  c = c / total_area_;
  for (auto& p : patterns_) p.assign(2 * nn, 0.0);
  for (int e = 0; e < n_elements(); ++e) {
    const auto& tri = mesh_.elements[e];
    Vec2 sum{};
    for (int i : tri) sum += perp(mesh_.nodes[i] - c);
    for (int i : tri) {
      patterns_[0][2 * i] += areas_[e] / 3.0;
      patterns_[1][2 * i + 1] += areas_[e] / 3.0;
      const Vec2 f_rot = (areas_[e] / 12.0) * (perp(mesh_.nodes[i] - c) + sum);
      patterns_[2][2 * i] += f_rot.x;
      patterns_[2][2 * i + 1] += f_rot.y;
    }
  }
  for (int p = 0; p < 3; ++p) {
    for (int i = 0; i < nn; ++i) {
      const Vec2 f{patterns_[p][2 * i], patterns_[p][2 * i + 1]};
      pattern_totals_[p][0] += f.x;
      pattern_totals_[p][1] += f.y;
      pattern_totals_[p][2] += cross(mesh_.nodes[i], f);
    }
  }
}

void BodyModel::solve_reduced(const Eigen::VectorXd& g, Eigen::VectorXd& u) const {
  const int ndof = 2 * n_nodes();
  Eigen::VectorXd gr(ndof - 3);
  for (int d = 0; d < ndof; ++d)
    if (reduced_[d] >= 0) gr[reduced_[d]] = g[d];
  const Eigen::VectorXd ur = factor_->ldlt.solve(gr);
  u.setZero(ndof);
  for (int d = 0; d < ndof; ++d)
    if (reduced_[d] >= 0) u[d] = ur[reduced_[d]];
}

void BodyModel::build_influence() {
  const int nb = n_boundary(), ne = n_elements(), ndof = 2 * n_nodes();
  const int ncol = 2 * nb + 3;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(ndof - 3, ncol);
  for (int j = 0; j < 2 * nb; ++j) {
    const int d = 2 * mesh_.boundary[j / 2] + j % 2;
    if (reduced_[d] >= 0) rhs(reduced_[d], j) = 1.0;
  }
  for (int p = 0; p < 3; ++p)
    for (int d = 0; d < ndof; ++d)
      if (reduced_[d] >= 0) rhs(reduced_[d], 2 * nb + p) = patterns_[p][d];
  const Eigen::MatrixXd x = factor_->ldlt.solve(rhs);
  s_.assign(static_cast<std::size_t>(3 * ne) * 2 * nb, 0.0);
  s_body_.assign(static_cast<std::size_t>(3 * ne) * 3, 0.0);
  dbb_.assign(static_cast<std::size_t>(2 * nb) * 2 * nb, 0.0);
  dbody_.assign(static_cast<std::size_t>(2 * nb) * 3, 0.0);
  auto u_at = [&](int col, int dof) { return reduced_[dof] >= 0 ? x(reduced_[dof], col) : 0.0; };
  for (int col = 0; col < ncol; ++col) {
    double* s = col < 2 * nb ? &s_[static_cast<std::size_t>(col) * 3 * ne]
                             : &s_body_[static_cast<std::size_t>(col - 2 * nb) * 3 * ne];
    for (int e = 0; e < ne; ++e) {
      const auto& tri = mesh_.elements[e];
      for (int r = 0; r < 3; ++r) {
        double v = 0.0;
        for (int c = 0; c < 6; ++c) v += db_[e][r][c] * u_at(col, 2 * tri[c / 2] + c % 2);
        s[r * ne + e] = v;
      }
    }
    for (int i = 0; i < 2 * nb; ++i) {
      const double ui = u_at(col, 2 * mesh_.boundary[i / 2] + i % 2);
      if (col < 2 * nb)
        dbb_[static_cast<std::size_t>(col) * 2 * nb + i] = ui;
      else
        dbody_[static_cast<std::size_t>(col - 2 * nb) * 2 * nb + i] = ui;
    }
  }
  if (!smooth_ptr_.empty()) {
    std::vector<double> tmp;
    for (int col = 0; col < ncol; ++col) {
      double* sc = col < 2 * nb ? &s_[static_cast<std::size_t>(col) * 3 * ne]
                                : &s_body_[static_cast<std::size_t>(col - 2 * nb) * 3 * ne];
      smooth_stresses(sc, sc + ne, sc + 2 * ne, tmp);
    }
  }
  if (options_.screen_bounds) build_screen_bounds();
  if (options_.influence_displacement) {
    std::vector<double>().swap(s_);
    std::vector<double>().swap(s_body_);
    const std::size_t nd = static_cast<std::size_t>(ndof);
    u_.assign(nd * 2 * nb, 0.0);
    u_body_.assign(nd * 3, 0.0);
    for (int col = 0; col < ncol; ++col)
      for (int d = 0; d < ndof; ++d) {
        if (col < 2 * nb)
          u_[static_cast<std::size_t>(col) * nd + d] = u_at(col, d);
        else
          u_body_[static_cast<std::size_t>(col - 2 * nb) * nd + d] = u_at(col, d);
      }
    if (options_.influence_float) {
      u_float_.assign(u_.begin(), u_.end());
      std::vector<double>().swap(u_);
    }
    return;
  }
  if (options_.influence_float) {
    s_float_.assign(s_.begin(), s_.end());
    std::vector<double>().swap(s_);
  }
}

std::size_t BodyModel::memory_bytes() const {
  std::size_t b = sizeof(*this);
  b += mesh_.nodes.size() * sizeof(Vec2) + mesh_.elements.size() * (sizeof(mesh_.elements[0]) + sizeof(int));
  b += centroids_.size() * (sizeof(Vec2) + 2 * sizeof(double) + sizeof(Mat36));
  b += (s_.size() + s_body_.size() + dbb_.size() + dbody_.size()) * sizeof(double);
  b += (s_float_.size() + u_float_.size()) * sizeof(float) + (u_.size() + u_body_.size()) * sizeof(double);
  b += 3 * patterns_[0].size() * sizeof(double);
  b += bound_.size() * sizeof(std::uint16_t) + (bound_scale_.size() + bound_node_.size()) * sizeof(double);
  b += static_cast<std::size_t>(factor_->ldlt.matrixL().nestedExpression().nonZeros()) * 12;
  b += static_cast<std::size_t>(stiffness_->nonZeros()) * 12;
  b += (smooth_ptr_.size() + smooth_idx_.size()) * sizeof(int) + smooth_w_.size() * sizeof(double);
  return b;
}

}  // namespace talus::fem
