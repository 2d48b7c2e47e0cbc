#pragma once
// The cached per-body FE model (docs/fem.md). Everything that depends only on the body's geometry
// and elasticity is computed once in the constructor and never changes afterwards: the mesh, the sparse
// Cholesky factorisation of the stiffness with three rigid-body DOFs fixed, the element stress matrices
// D B, the boundary parametrisation (fem::Boundary), the body-force patterns and (optionally) the
// influence data (fem::Influence), so that a new load set costs a few sparse dot products instead of a
// back-substitution.
//
// Thread safety: a BodyModel is immutable after construction; any number of threads may call its const
// methods at once, each with its own Workspace. Results do not depend on the thread count.
//
// Internal sign convention: stresses tension positive (use fem/stress.hpp to convert at the interface).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/vec2.hpp"
#include "fem/boundary.hpp"
#include "fem/cst.hpp"
#include "fem/influence.hpp"
#include "fem/load_case.hpp"
#include "fem/mesh.hpp"
#include "fem/options.hpp"
#include "fem/recovery.hpp"
#include "fem/relieved_stresses.hpp"
#include "fem/workspace.hpp"

namespace talus::fem {

class BodyModel {
 public:
  // `polygon`: a convex polygon in the body's own frame (m). Throws std::invalid_argument if invalid.
  // `on_influence`, when given and the options keep influence data, is called once during construction
  // with the exact influence data (RelievedStresses).
  BodyModel(std::span<const Vec2> polygon, const BodyModelOptions& options,
            const std::function<void(const RelievedStresses&)>& on_influence = {});
  BodyModel(BodyModel&&) noexcept;
  BodyModel& operator=(BodyModel&&) noexcept;
  ~BodyModel();

  const Mesh& mesh() const { return mesh_; }
  const Elastic& elastic() const { return options_.elastic; }
  int n_elements() const { return static_cast<int>(mesh_.elements.size()); }
  int n_nodes() const { return static_cast<int>(mesh_.nodes.size()); }
  int n_boundary() const { return static_cast<int>(mesh_.boundary.size()); }
  std::span<const Vec2> centroids() const { return centroids_; }
  std::span<const double> areas() const { return areas_; }  // m^2
  double area() const { return total_area_; }
  double sqrt_area() const { return size_; }  // m: the body's length scale (kept, not recomputed)
  // Strength factor of each element (1 outside weak zones), and its reciprocal.
  std::span<const double> strength_factors() const { return strength_; }
  std::span<const double> inverse_strength_factors() const { return inv_strength_; }
  // The boundary parametrisation, where loads and supports are placed.
  const Boundary& boundary() const { return boundary_; }
  bool has_influence() const { return !influence_.empty(); }
  const Influence& influence() const { return influence_; }
  std::size_t memory_bytes() const;
  // A hint, no effect on any result: asks the memory system for the model's own fields that an analysis
  // reads first (the boundary's arrays' bounds, the mesh sizes, the length scale, the influence data's
  // bounds). A caller that analyses many models in turn asks for the next one's while it analyses one, so
  // that the data a check reads next need not wait for them.
  void prefetch_fields() const;

  // Solves the load case: support reactions, body-force balance, element stresses (into ws).
  SolveStatus solve(const LoadCase& lc, Workspace& ws, SolvePath path = SolvePath::kAuto) const;
  // Only the boundary forces and reactions (no stresses); used by callers that recover stresses lazily.
  SolveStatus solve_forces(const LoadCase& lc, Workspace& ws, SolvePath path = SolvePath::kAuto) const;
  // Element stresses from ws.gb and ws.body through the influence data (requires has_influence()).
  void stresses_from_influence(Workspace& ws) const;

  // The pinned route: with influence data, a load case of one to four well-posed constraints and no
  // inertia is solved at fixed size from the few entries of the boundary flexibility it needs (the DEM's
  // `paper` supports: two pins, or a pin and a roller). Whether solve_forces() takes it for this load case,
  // or for supports along `directions` at the patch means `points` (one per constraint); and
  // solve_forces() by that route alone, bit for bit, false (ws unspecified) where it does not apply or the
  // system is within round-off of singular.
  bool pinned_route_applies(const LoadCase& lc) const;
  bool pinned_route_applies(std::span<const Vec2> directions, std::span<const Vec2> points) const;
  bool solve_pinned_forces(const LoadCase& lc, Workspace& ws) const;

  // Resultant of the body forces of the solved case (the inertia balance), N.
  Vec2 body_force(const Workspace& ws) const;
  // Full nodal force vector of the solved case (loads, reactions and body forces), N, 2 n_nodes.
  Eigen::VectorXd nodal_forces(const Workspace& ws) const;
  // K u for a displacement vector (internal nodal forces), N.
  Eigen::VectorXd internal_forces(const Eigen::VectorXd& u) const;

 private:
  struct Factor;
  std::vector<CstGeometry> build_matrices();
  int hold_rigid_body_dofs();  // fixed_dofs_, reduced_; returns the number of reduced DOFs
  std::vector<CstGeometry> build_element_data(const Mat3& dmat);  // db_
  void build_patterns();
  void build_influence(const std::function<void(const RelievedStresses&)>& on_influence);
  struct SupportBlocks {
    int n = 0;                  // supported patches
    int slot[4] = {};           // per constraint: its patch among them
    double w[4][4][2][2] = {};  // W(P_a, P_b) for a <= b
    double h[4][2] = {};
  };
  void support_blocks(const LoadCase& lc, Workspace& ws, SupportBlocks& out) const;
  Eigen::VectorXd full_load(const Workspace& ws) const;
  void solve_reduced(const Eigen::VectorXd& g, Eigen::VectorXd& u) const;  // K0 u = g, u_fixed = 0
  SolveStatus balance(const LoadCase& lc, Workspace& ws, bool use_influence) const;
  void constraint_block_influence(const LoadCase& lc, Workspace& ws, double kappa) const;
  void constraint_block_direct(const LoadCase& lc, Workspace& ws, double kappa) const;
  void stresses_from_displacement(Workspace& ws) const;

  BodyModelOptions options_;
  Mesh mesh_;
  // The boundary and the body's size next to each other: a screened check reads both and little else of
  // the model's own fields (prefetch_fields).
  double total_area_ = 0.0;
  double size_ = 0.0;  // sqrt(total_area_), m: the supports' moment-arm scale
  Boundary boundary_;
  std::vector<Vec2> centroids_;
  std::vector<double> areas_;
  std::vector<double> strength_;
  std::vector<double> inv_strength_;
  std::vector<Mat36> db_;  // D B per element, Pa/m
  Recovery recovery_;
  std::array<int, 3> fixed_dofs_{};              // the three rigid-body DOFs held at zero in K0
  std::vector<int> reduced_;                     // full DOF -> reduced index, -1 for fixed DOFs
  std::array<std::vector<double>, 3> patterns_;  // body-force patterns, nodal forces per unit coefficient
  std::array<std::array<double, 3>, 3> pattern_totals_{};  // [pattern][fx, fy, moment about origin]
  std::unique_ptr<Factor> factor_;
  std::unique_ptr<Eigen::SparseMatrix<double>> stiffness_;  // full K (singular), for checks
  Influence influence_;
};

}  // namespace talus::fem
