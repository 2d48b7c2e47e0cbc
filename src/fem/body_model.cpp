#include "fem/body_model.hpp"

#include "core/prefetch.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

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

BodyModel::BodyModel(std::span<const Vec2> polygon, const BodyModelOptions& options,
                     const std::function<void(const RelievedStresses&)>& on_influence)
    : options_(options) {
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
  boundary_ = Boundary(mesh_, polygon);
  const std::vector<CstGeometry> geo = build_matrices();
  recovery_ = Recovery(mesh_, geo, areas_, constitutive(options_.elastic), options_.stress_recovery);
  if (options.stress_influence) build_influence(on_influence);
}

BodyModel::BodyModel(BodyModel&&) noexcept = default;
BodyModel& BodyModel::operator=(BodyModel&&) noexcept = default;
BodyModel::~BodyModel() = default;

std::vector<CstGeometry> BodyModel::build_matrices() {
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
  stiffness_ = std::make_unique<Eigen::SparseMatrix<double>>(2 * nn, 2 * nn);
  stiffness_->setFromTriplets(full.begin(), full.end());
  Eigen::SparseMatrix<double> kred(nr, nr);
  kred.setFromTriplets(red.begin(), red.end());
  factor_ = std::make_unique<Factor>();
  factor_->ldlt.compute(kred);
  if (factor_->ldlt.info() != Eigen::Success) throw std::runtime_error("stiffness factorisation failed");
  build_patterns();
  return geo;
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
  for (int e = 0; e < ne; ++e) {
    const auto& tri = mesh_.elements[e];
    geo[e] = cst_geometry(mesh_.nodes[tri[0]], mesh_.nodes[tri[1]], mesh_.nodes[tri[2]]);
    db_[e] = stress_displacement(dmat, strain_displacement(geo[e]));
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

void BodyModel::build_influence(const std::function<void(const RelievedStresses&)>& on_influence) {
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
  Influence::Columns c;
  c.stress.assign(static_cast<std::size_t>(3 * ne) * 2 * nb, 0.0);
  c.stress_body.assign(static_cast<std::size_t>(3 * ne) * 3, 0.0);
  c.flex.assign(static_cast<std::size_t>(2 * nb) * 2 * nb, 0.0);
  c.flex_body.assign(static_cast<std::size_t>(2 * nb) * 3, 0.0);
  auto u_at = [&](int col, int dof) { return reduced_[dof] >= 0 ? x(reduced_[dof], col) : 0.0; };
  auto stress_column = [&](int col) {
    return col < 2 * nb ? &c.stress[static_cast<std::size_t>(col) * 3 * ne]
                        : &c.stress_body[static_cast<std::size_t>(col - 2 * nb) * 3 * ne];
  };
  for (int col = 0; col < ncol; ++col) {
    double* s = stress_column(col);
    for (int e = 0; e < ne; ++e) {
      const auto& tri = mesh_.elements[e];
      for (int r = 0; r < 3; ++r) {
        double v = 0.0;
        for (int k = 0; k < 6; ++k) v += db_[e][r][k] * u_at(col, 2 * tri[k / 2] + k % 2);
        s[r * ne + e] = v;
      }
    }
    for (int i = 0; i < 2 * nb; ++i) {
      const double ui = u_at(col, 2 * mesh_.boundary[i / 2] + i % 2);
      if (col < 2 * nb)
        c.flex[static_cast<std::size_t>(col) * 2 * nb + i] = ui;
      else
        c.flex_body[static_cast<std::size_t>(col - 2 * nb) * 2 * nb + i] = ui;
    }
  }
  std::vector<double> tmp;
  for (int col = 0; col < ncol; ++col) {
    double* sc = stress_column(col);
    recovery_.smooth(sc, sc + ne, sc + 2 * ne, tmp);
  }
  if (on_influence)
    on_influence(RelievedStresses(ne, c.stress, c.stress_body, boundary_.nodes(), pattern_totals_));
  if (options_.influence_displacement) {
    const std::size_t nd = static_cast<std::size_t>(ndof);
    c.displacement.assign(nd * 2 * nb, 0.0);
    c.displacement_body.assign(nd * 3, 0.0);
    for (int col = 0; col < ncol; ++col)
      for (int d = 0; d < ndof; ++d) {
        if (col < 2 * nb)
          c.displacement[static_cast<std::size_t>(col) * nd + d] = u_at(col, d);
        else
          c.displacement_body[static_cast<std::size_t>(col - 2 * nb) * nd + d] = u_at(col, d);
      }
  }
  influence_ =
      Influence(std::move(c), ne, n_nodes(), nb, options_.influence_displacement, options_.influence_float);
}

void BodyModel::prefetch_fields() const {
  // Each field may straddle two lines: prefetch_range asks for both.
  auto ask = [](const auto& field) { prefetch_range(&field, sizeof(field)); };
  ask(mesh_.elements);
  ask(mesh_.boundary);
  ask(size_);
  ask(boundary_);
  ask(influence_);
}

std::size_t BodyModel::memory_bytes() const {
  std::size_t b = sizeof(*this);
  b += mesh_.nodes.size() * sizeof(Vec2) + mesh_.elements.size() * (sizeof(mesh_.elements[0]) + sizeof(int));
  b += centroids_.size() * (sizeof(Vec2) + 2 * sizeof(double) + sizeof(Mat36));
  b += influence_.memory_bytes() + recovery_.memory_bytes();
  b += 3 * patterns_[0].size() * sizeof(double);
  b += static_cast<std::size_t>(factor_->ldlt.matrixL().nestedExpression().nonZeros()) * 12;
  b += static_cast<std::size_t>(stiffness_->nonZeros()) * 12;
  return b;
}

}  // namespace talus::fem
