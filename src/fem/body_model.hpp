#pragma once
// The cached per-body FE model (METHOD.md section 5). Everything that depends only on the body's geometry
// and elasticity is computed once in the constructor and never changes afterwards: the mesh, the sparse
// Cholesky factorisation of the stiffness with three rigid-body DOFs fixed, the element stress matrices
// D B, the boundary parametrisation, the body-force patterns and (optionally) the influence data
//   S  : element stresses per unit force at each boundary DOF   (3 n_e x 2 n_b)
//   Dbb: boundary displacements per unit force at each boundary DOF (2 n_b x 2 n_b)
// so that a new load set costs a few sparse dot products instead of a back-substitution.
//
// Thread safety: a BodyModel is immutable after construction; any number of threads may call its const
// methods at once, each with its own Workspace. Results do not depend on the thread count.
//
// Internal sign convention: stresses tension positive (use fem/stress.hpp to convert at the interface).
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/vec2.hpp"
#include "fem/branchless.hpp"
#include "fem/cst.hpp"
#include "fem/mesh.hpp"

namespace talus::fem {

// std::fmod(s, p) for p > 0, bit for bit, without the library call in the cases an arc position meets:
// s in [0, p) is itself; s in [p, 2p) gives s - p, which is exact (Sterbenz) as fmod's result is; s in
// (-p, 0) keeps its sign and value, as fmod does. Anything else (and NaN) goes to std::fmod.
inline double fmod_positive(double s, double p) {
  if (s >= 0.0 && s < p) return s;
  if (s >= p && s < 2.0 * p) return s - p;
  if (s < 0.0 && s > -p) return s;
  return std::fmod(s, p);
}

// How an element's stress is recovered from the nodal displacements (a linear map of u in every case, so
// the influence data, the screen's bounds and the check path keep their form).
enum class StressRecovery {
  kCompatible,  // D B_e u: the element's own constant strain (the default, with either stiffness)
  // D times the mean over the element of the edge-smoothed strain field: the element is split into three
  // equal sub-triangles, one in each of its edges' smoothing domains, so the element strain is
  // (1/3) sum over its edges of eps_k, eps_k = sum_{t at edge k} A_t eps_t / sum A_t (the ES-FEM strain
  // of the edge's domain). Consistent with edge_smoothing's stiffness.
  kEdgeMean,
  // The same, but the three edges' strains weighted by their whole domains' areas A_k.
  kEdgeAreaWeighted,
};

struct BodyModelOptions {
  MeshOptions mesh;
  Elastic elastic;
  // Stiffness from edge-based smoothed strains (ES-FEM, Liu, Nguyen-Thoi & Lam 2009): the strain on the
  // smoothing domain of each mesh edge (a third of each adjacent triangle) is the area-weighted mean of the
  // adjacent triangles' constant strains, K = sum_edges t A_k Bk^T D Bk. Same nodes and DOFs as the CST,
  // passes the patch test, softer and more accurate at ~200 elements (docs/fem.md: the Brazilian centre
  // stresses within 1.5 % at 206 elements instead of 4.7 %). false (the default for now): the plain CST
  // stiffness sum_e t A_e B^T D B. Element stresses are D B u in both cases unless stress_recovery says
  // otherwise, so the check path is the same.
  bool edge_smoothing = false;
  // Recovery of the element stresses (docs/fem.md; config key fem.stress_recovery): kCompatible is the
  // default; kEdgeMean is the recovery consistent with edge_smoothing (docs/validation.md, the recovery
  // tables).
  StressRecovery stress_recovery = StressRecovery::kCompatible;
  // Precompute S and Dbb (about 8 (3 n_e + 2 n_b) 2 n_b bytes, ~0.35 MB for 200 elements). Without it every
  // analysis runs a sparse back-substitution instead (the "direct" path).
  bool stress_influence = true;
  // Cache nodal displacements per unit boundary force (U: 2 n_nodes x 2 n_b) and recover the element
  // stresses as (D B)_e u_e, instead of caching the element stresses (S: 3 n_e x 2 n_b, ~2.6x larger).
  // The check's hot loop is memory-bound, so the smaller matrix is as fast and needs less memory.
  bool influence_displacement = true;
  // Store the influence matrix in single precision: half the traffic of the check's memory-bound loop and
  // ~25 % less memory per particle, for a relative stress error of ~1e-7 (S) or ~1e-6 (U, whose stresses
  // are differences of displacements) - far below any modelling error. Accumulation is always in double.
  bool influence_float = true;
  // Cache the breakage screen's bounds (needs stress_influence): for every element and boundary node, an
  // upper bound on the stress a unit force at that node can cause in that element (~4 n_e n_b bytes,
  // ~40 kB for 200 elements). They let a DEM check prove that a particle cannot break without analysing
  // it (screen/screen.hpp).
  bool screen_bounds = true;
};

// A unit force spread over boundary nodes: weights sum to 1. As a load it carries force F as w_i F at
// boundary node i; as a support it holds the weighted mean displacement sum w_i u_i (a distributing
// coupling, work-conjugate to the load).
struct PatchEntry {
  int bnode;      // index into the boundary loop
  double weight;  // dimensionless
};
struct Patch {
  int begin = 0;  // range in LoadCase::entries
  int end = 0;
  Vec2 mean;  // sum w_i x_i, m: the point through which the patch's resultant acts
};

// What arc_position last found for a point p_h: the corner run holding the nearest boundary point, and
// a lower bound on the distance from p_h to every other run, less a rounding allowance (clearance, m).
// The distance to a set is 1-Lipschitz, so for a point p every other run is at least clearance -
// |p - p_h| - allowance away; when p's distance to the hint's run is below that, the run is the strict
// nearest and the full search would pick it, with the same arithmetic. A speed hint only: any hint of
// the same model (its run and clearance refer to that model's corners) gives the same result, stale,
// from another point or default. Allowance: 1e-12 (coordinate_scale() +
// |p|_1) per distance, some hundred times the rounding of a run's computed distance (~12 ulp of that
// scale: the projection parameter, the projected point, the difference and the square root).
struct ArcHint {
  Vec2 at{};
  double clearance = -1.0;  // m; <= 0: no hint
  int run = -1;
};

// One load set: loads and supports on patches, plus whether the body's inertia balances what is left.
struct LoadCase {
  struct Load {
    int patch;
    Vec2 force;  // N
  };
  struct Constraint {
    int patch;
    Vec2 direction;  // unit vector: the patch's mean displacement along it is held at zero
  };
  std::vector<PatchEntry> entries;
  std::vector<Patch> patches;
  std::vector<Load> loads;
  std::vector<Constraint> constraints;
  // Equilibrium support: the net force and moment of the loads are balanced by the d'Alembert body force
  // -rho t (a + alpha x r) of the rigid body (independent of rho). Constraints are then normally empty.
  bool inertia = false;

  void clear() {
    entries.clear();
    patches.clear();
    loads.clear();
    constraints.clear();
    inertia = false;
  }
};

// Adds the consistent nodal forces of a resultant f (N) on patch `patch` to a boundary force vector g
// (2 n_b, N): each entry's weight times f at its node.
inline void spread(const LoadCase& lc, int patch, Vec2 f, std::vector<double>& g) {
  const Patch& pa = lc.patches[patch];
  for (int i = pa.begin; i < pa.end; ++i) {
    g[2 * lc.entries[i].bnode] += lc.entries[i].weight * f.x;
    g[2 * lc.entries[i].bnode + 1] += lc.entries[i].weight * f.y;
  }
}

enum class SolveStatus {
  kOk,
  kUnbalanced,  // no supports, no inertia and the loads are not self-equilibrated
  kMechanism,   // the supports leave a rigid-body motion free
};

enum class SolvePath { kAuto, kInfluence, kDirect };

// Per-thread scratch and the results of the last solve. Reuse one per thread: buffers keep their capacity.
struct Workspace {
  std::vector<double> gb;             // boundary nodal forces: loads + support reactions, N (2 n_b)
  std::array<double, 3> body{};       // body-force coefficients (N/m^2): x, y, rotation
  std::vector<double> reactions;      // per constraint: reaction force along its direction, N
  std::array<double, 3> rigid{};      // rigid motion (ux, uy m; rotation rad) that makes the supports hold
  std::vector<double> sxx, syy, sxy;  // element stresses, Pa, tension positive
  Eigen::VectorXd u;                  // nodal displacements (2 n_nodes), direct path only, m
  // scratch
  Eigen::MatrixXd sys;
  Eigen::VectorXd rhs, sol, tmp;
  std::vector<Eigen::VectorXd> cols;
  std::vector<int> loaded;          // the loaded DOFs (gb != 0), ascending
  std::vector<int> loaded_runs;     // solve_supports_small: the loaded nodes as DOF runs, begin/end pairs
  std::vector<unsigned char> rows;  // constraint_block_influence: the rows of D v_k it forms (flags, list)
  std::vector<int> row_list;
  std::vector<PatchEntry> support_nodes;  // estimate_boundary_forces: the supported patches, node by node
  std::vector<int> support_runs;          // support_blocks: their DOFs as runs, begin/end pairs
  std::vector<double> wk;
  std::vector<double> uacc;
  std::vector<double> smooth_tmp;  // stress recovery other than kCompatible
  Eigen::FullPivLU<Eigen::MatrixXd> lu;
};

class BodyModel {
 public:
  // `polygon`: a convex polygon in the body's own frame (m). Throws std::invalid_argument if invalid.
  BodyModel(std::span<const Vec2> polygon, const BodyModelOptions& options);

  const Mesh& mesh() const { return mesh_; }
  const Elastic& elastic() const { return options_.elastic; }
  int n_elements() const { return static_cast<int>(mesh_.elements.size()); }
  int n_nodes() const { return static_cast<int>(mesh_.nodes.size()); }
  int n_boundary() const { return static_cast<int>(mesh_.boundary.size()); }
  std::span<const Vec2> centroids() const { return centroids_; }
  std::span<const double> areas() const { return areas_; }  // m^2
  double area() const { return total_area_; }
  double sqrt_area() const { return size_; }  // m: the body's length scale (kept, not recomputed)
  // Strength factor of each element (1 outside weak zones).
  std::span<const double> strength_factors() const { return strength_; }
  std::span<const double> inverse_strength_factors() const { return inv_strength_; }
  bool has_influence() const { return !s_.empty() || !s_float_.empty() || !u_.empty() || !u_float_.empty(); }
  std::size_t memory_bytes() const;

  // Boundary parametrised by arc length s in [0, perimeter), counter-clockwise from boundary node 0.
  double perimeter() const { return arc_.back(); }
  double arc_position(Vec2 p) const;  // arc length of the boundary point nearest to p
  // The same value bit for bit, found faster for a point near the one the hint was last refreshed with:
  // when the hint proves that its run is still the strictly nearest, only that run is measured (see
  // ArcHint); otherwise every run is, and the hint is refreshed.
  double arc_position(Vec2 p, ArcHint& hint) const;  // inline below: its hinted path is most calls
  // An upper bound on |x| + |y| of every corner, plus the perimeter, m: the length scale of the boundary
  // data's rounding (ArcHint, and the arc choice of screen::PatchHint).
  double coordinate_scale() const { return coordinate_scale_; }
  Vec2 boundary_point(double s) const;
  Vec2 boundary_tangent(double s) const;  // unit, counter-clockwise
  // The boundary edge (from boundary node k to k + 1) that holds arc position s (any real s, taken modulo
  // the perimeter): the last k with arc_lengths()[k] <= s.
  int edge_at(double s) const;  // inline below, with its rare cases out of line (edge_search)
  std::span<const double> arc_lengths() const {
    return arc_;
  }  // at boundary node k (n_b + 1: last = perimeter)
  std::span<const Vec2> boundary_nodes() const { return boundary_xy_; }  // boundary node k's position
  // Adds to `lc` a patch spreading a unit force uniformly over the arc [s0, s1] (s0 <= s1 <= s0 +
  // perimeter; wraps around). A zero-length arc is a point force at s0 shared by its edge's two nodes.
  // Returns the patch index.
  int add_arc_patch(LoadCase& lc, double s0, double s1) const;
  // The weights that add_arc_patch(lc, s0, s1) gives its entries, in their order: visit(bnode, weight)
  // for each (the same arithmetic, so sums over them equal sums over the entries bit for bit).
  template <class Visit>
  void for_each_arc_weight(double s0, double s1, Visit&& visit) const;
  int add_node_patch(LoadCase& lc, int bnode) const;
  // A hint, no effect on any result: asks the memory system for the boundary data that placing contact
  // patches reads (corners, arc lengths, boundary nodes), so that a check of a model in main memory
  // waits for those cache misses together rather than one after another.
  void prefetch_boundary() const;
  // Its part that finding arc positions and arc weights reads (corners, arc lengths; no node positions).
  void prefetch_arcs() const;
  // A hint as well: asks for the model's own fields that prefetch_boundary() and a check read first (the
  // boundary arrays' bounds, the mesh sizes), so that a prefetch_boundary() one body later need not wait
  // for them.
  void prefetch_fields() const;

  // Solves the load case: support reactions, body-force balance, element stresses (into ws).
  SolveStatus solve(const LoadCase& lc, Workspace& ws, SolvePath path = SolvePath::kAuto) const;
  // Only the boundary forces and reactions (no stresses); used by callers that recover stresses lazily.
  SolveStatus solve_forces(const LoadCase& lc, Workspace& ws, SolvePath path = SolvePath::kAuto) const;
  // Element stresses from ws.gb and ws.body via S (requires has_influence()).
  void stresses_from_influence(Workspace& ws) const;

  // The breakage screen's data (fem/body_model_screen.cpp). For element e and boundary node k,
  // b_ek = stress_bound(k, e) >= max over unit vectors d of |sigma_e(d at node k)|_2: the spectral norm of
  // the stress that a unit force at node k causes in element e when the body's inertia balances that
  // force (inertia relief). Any load set whose forces and body forces are in equilibrium - loads plus
  // support reactions, or loads plus the d'Alembert body force - produces the stress
  // sum_k sigma(f_k at node k) of its boundary nodal forces f_k alone, so |sigma_e|_2 <= sum_k |f_k| b_ek.
  // Stored node-major and quantised to 16 bits per node: b_ek = stress_bound_scale(k) *
  // stress_bound_column(k)[e], every level rounded up, so each stored bound exceeds the exact one by less
  // than 1/65535 of the node's largest (the screen sums the columns of the few nodes whose force changed,
  // for every element at once: half the memory traffic of single precision). node_stress_bounds()[k] =
  // max_e b_ek.
  bool has_screen_bounds() const { return !bound_.empty(); }
  std::span<const std::uint16_t> stress_bound_column(int k) const {
    return {&bound_[static_cast<std::size_t>(k) * mesh_.elements.size()], mesh_.elements.size()};
  }
  double stress_bound_scale(int k) const { return bound_scale_[k]; }  // Pa/N per level
  double stress_bound(int k, int e) const { return bound_scale_[k] * stress_bound_column(k)[e]; }  // Pa/N
  std::span<const double> node_stress_bounds() const { return bound_node_; }
  // An upper bound on a^T D a / |a|^2 over the self-equilibrated boundary nodal force vectors a (D the
  // boundary flexibility, m/N): the largest eigenvalue of D on that subspace, plus a margin for its
  // rounding. The breakage screen's statics level bounds the work a small change does with it. Computed
  // at each call (one 2 n_b symmetric eigenproblem, ~1.8 M instructions for 200 elements, ~9 %
  // of building the model; docs/performance.md): the screen asks once per
  // body, and only for bodies it can screen. 0 without influence data.
  double equilibrated_flexibility_bound() const;
  // u = D f, m, for a boundary nodal force vector f (2 n_b, N), from the rows of D at f's non-zero DOFs.
  void boundary_displacements(const std::vector<double>& f, std::vector<double>& u) const;
  // Whether solve_forces() takes the fixed-size pinned route for this load case (estimate_boundary_forces
  // with supports): influence data, no inertia, one to four constraints, well posed.
  bool pinned_route_applies(const LoadCase& lc) const;
  // The same answer for a load case held by two pins, x and y on a patch with mean m1, then x and y on
  // one with mean m2, no inertia (breakage::two_pins), from the means alone.
  bool two_pin_route_applies(Vec2 m1, Vec2 m2) const;
  // The boundary nodal forces ws.gb (loads + support reactions) of a load case for the breakage screen.
  // With supports it is solve_forces() itself, bit for bit, whenever solve() takes the fixed-size route
  // (solve_supports_small: up to four constraints, well posed), so that a check the screen cannot skip
  // goes on from these forces without solving again. With `inertia` the loads alone (the body force that
  // balances them is implied by the inertia-relief bounds). Returns false - and the caller must take the
  // full route - when it does not apply: no influence data, no supports and no inertia, supports with
  // the inertia, more than four constraints, or supports that come anywhere near a mechanism (where
  // solve() might fall back).
  bool estimate_boundary_forces(const LoadCase& lc, Workspace& ws) const;

  // Resultant of the body forces of the solved case (the inertia balance), N.
  Vec2 body_force(const Workspace& ws) const;
  // Full nodal force vector of the solved case (loads, reactions and body forces), N, 2 n_nodes.
  Eigen::VectorXd nodal_forces(const Workspace& ws) const;
  // K u for a displacement vector (internal nodal forces), N.
  Eigen::VectorXd internal_forces(const Eigen::VectorXd& u) const;

 private:
  // The body's vertices (ccw), for O(n_vertices) projections; one array, so that a check whose model is
  // in main memory waits for few cache lines.
  struct Corner {
    Vec2 at;
    Vec2 edge;           // to the next corner
    double length2 = 0;  // its squared length
    double arc = 0;      // arc length of the corner
    double run = 0;      // arc length from it to the next corner
  };
  // The squared distance from p to a corner's run and the arc position of the run's nearest point (the
  // one expression both of arc_position's searches use, so that they agree bit for bit; contraction is
  // off project-wide).
  static double run_distance2(const Corner& c, Vec2 p, double& s) {
    const double t = clamp01(dot(p - c.at, c.edge) / c.length2);
    s = c.arc + t * c.run;
    return length_squared(c.at + t * c.edge - p);
  }
  double arc_position_search(Vec2 p, ArcHint& hint) const;  // every run measured, the hint refreshed
  int edge_search(double s) const;                          // edge_at outside its window
  struct Factor;
  void build_matrices();
  int hold_rigid_body_dofs();  // fixed_dofs_, reduced_; returns the number of reduced DOFs
  std::vector<CstGeometry> build_element_data(const Mat3& dmat);  // db_, gx_, gy_, dof_, d11_...
  void build_patterns();
  void build_influence();
  void build_screen_bounds();
  struct SupportBlocks {
    int n = 0;                  // supported patches
    int slot[4] = {};           // per constraint: its patch among them
    double w[4][4][2][2] = {};  // W(P_a, P_b) for a <= b
    double h[4][2] = {};
  };
  void support_blocks(const LoadCase& lc, Workspace& ws, SupportBlocks& out) const;
  // The reactions of up to four well-posed constraints without inertia from the saddle-point system of
  // balance() assembled from the few Dbb entries it needs and solved at fixed size (partial pivoting):
  // sets ws.gb, reactions, rigid and body (zero). Returns false when it does not apply or the system is
  // within round-off of singular; balance() then takes its rank-revealing LU route, which decides between
  // a solution and a mechanism.
  bool solve_supports_small(const LoadCase& lc, Workspace& ws) const;
  Eigen::VectorXd full_load(const Workspace& ws) const;
  void solve_reduced(const Eigen::VectorXd& g, Eigen::VectorXd& u) const;  // K0 u = g, u_fixed = 0
  SolveStatus balance(const LoadCase& lc, Workspace& ws, bool use_influence) const;
  void constraint_block_influence(const LoadCase& lc, Workspace& ws, double kappa) const;
  void constraint_block_direct(const LoadCase& lc, Workspace& ws, double kappa) const;
  void stresses_from_displacement(Workspace& ws) const;
  // sigma_e <- sum_t M_et sigma_t (the recovery's smoothing of the compatible stresses; no-op for
  // kCompatible). D is the same in every element, so smoothing the stresses is smoothing the strains.
  void smooth_stresses(double* sxx, double* syy, double* sxy, std::vector<double>& tmp) const;
  void build_smoothing();

  BodyModelOptions options_;
  Mesh mesh_;
  std::vector<Vec2> centroids_;
  std::vector<double> areas_;
  std::vector<double> strength_;
  std::vector<double> inv_strength_;
  std::vector<Mat36> db_;  // D B per element, Pa/m
  // Recovery smoothing M (CSR, <= 4 entries per row), empty for kCompatible.
  std::vector<int> smooth_ptr_, smooth_idx_;
  std::vector<double> smooth_w_;
  // The same data compactly for the check's recovery loop (structure of arrays): shape-function gradients
  // gx[3 e + i], gy[3 e + i] (1/m) and the element's DOF base 2 n_i; D is applied per element from
  // d11_, d12_, d33_ (Pa). 60 bytes per element instead of the 156 of D B and the node triple.
  std::vector<double> gx_, gy_;
  std::vector<int> dof_;
  double d11_ = 0.0, d12_ = 0.0, d33_ = 0.0;
  double total_area_ = 0.0;
  double size_ = 0.0;              // sqrt(total_area_), m: the supports' moment-arm scale
  std::vector<double> arc_;        // arc length at boundary node k (size n_b + 1; last = perimeter)
  double nodes_per_length_ = 0.0;  // n_b / perimeter, 1/m: edge_at's first guess
  double coordinate_scale_ = 0.0;  // see coordinate_scale()
  std::vector<Vec2> boundary_xy_;  // boundary node k's position (mesh_.nodes[mesh_.boundary[k]])
  std::vector<Corner> corners_;
  std::vector<int> bnode_of_node_;               // boundary index of each node, -1 if interior
  std::array<int, 3> fixed_dofs_{};              // the three rigid-body DOFs held at zero in K0
  std::vector<int> reduced_;                     // full DOF -> reduced index, -1 for fixed DOFs
  std::array<std::vector<double>, 3> patterns_;  // body-force patterns, nodal forces per unit coefficient
  std::array<std::array<double, 3>, 3> pattern_totals_{};  // [pattern][fx, fy, moment about origin]
  std::shared_ptr<const Factor> factor_;
  std::shared_ptr<const Eigen::SparseMatrix<double>> stiffness_;  // full K (singular), for checks
  // Influence data (column-major): s_ column j = [sxx(n_e), syy(n_e), sxy(n_e)] for boundary DOF j.
  std::vector<double> s_;       // 3 n_e x 2 n_b (double precision), or empty
  std::vector<float> s_float_;  // the same in single precision, or empty
  std::vector<double> s_body_;  // 3 n_e x 3
  // or (influence_displacement) nodal displacements: column j = u(2 n_nodes) for boundary DOF j
  std::vector<double> u_;
  std::vector<float> u_float_;
  std::vector<double> u_body_;        // 2 n_nodes x 3
  std::vector<double> dbb_;           // 2 n_b x 2 n_b
  std::vector<double> dbody_;         // 2 n_b x 3: boundary displacements per body pattern
  std::vector<std::uint16_t> bound_;  // n_b x n_e: screen bounds b_ek in levels, node-major
  std::vector<double> bound_scale_;   // n_b: Pa/N per level
  std::vector<double> bound_node_;    // n_b: max over the elements, Pa/N
};

inline double BodyModel::arc_position(Vec2 p, ArcHint& hint) const {
  const int nc = static_cast<int>(corners_.size());
  if (hint.run >= 0 && hint.run < nc) {
    // Every other run is at least `room` from p (|p - p_h| <= its 1-norm; 1e-12: that sum's rounding),
    // and the hint's run nearer than that (the square's rounding inside the factor): strictly nearest.
    const double allowance = 1e-12 * (coordinate_scale_ + std::abs(p.x) + std::abs(p.y));
    const double moved = (std::abs(p.x - hint.at.x) + std::abs(p.y - hint.at.y)) * (1.0 + 1e-12);
    const double room = hint.clearance - allowance - moved;
    double s;
    const double d2 = run_distance2(corners_[hint.run], p, s);
    if (room > 0.0 && d2 < room * room * (1.0 - 1e-12)) return fmod_positive(s, perimeter());
  }
  return arc_position_search(p, hint);
}

inline int BodyModel::edge_at(double s) const {
  // The last k with arc_[k] <= s, which std::upper_bound - 1 would find (arc_[0] = 0 <= s < arc_[nb]):
  // boundary nodes are nearly evenly spaced, so a proportional guess is a step or two away from it (in
  // biaxial-wb-500: 44 % exact, 98.5 % within two). In the window of five edges [lo, lo + 5) around it,
  // k is lo plus the number of arc_[lo + 1 .. lo + 4] at or below s: independent loads and no branch,
  // where stepping from the guess would chain them. Outside the window, or for s outside [0, p) after
  // the reduction: edge_search.
  const double p = perimeter();
  s = fmod_positive(s, p);
  if (s < 0.0) s += p;
  const int nb = n_boundary();
  if (nb >= 5 && s >= 0.0 && s < p) {
    const double* arc = arc_.data();
    const int k = std::min(static_cast<int>(s * nodes_per_length_), nb - 1);
    const int lo = std::clamp(k - 2, 0, nb - 5);
    const int in = (arc[lo + 1] <= s) + (arc[lo + 2] <= s) + (arc[lo + 3] <= s) + (arc[lo + 4] <= s);
    if (arc[lo] <= s && s < arc[lo + 5]) return lo + in;
  }
  return edge_search(s);
}

template <class Visit>
void BodyModel::for_each_arc_weight(double s0, double s1, Visit&& visit) const {
  const int nb = n_boundary();
  const double p = perimeter();
  const double len = std::min(s1 - s0, p);
  int k = edge_at(s0);
  double base = std::floor(s0 / p) * p;  // unwrapped arc position of boundary node 0 for this lap
  if (s0 - base < arc_[k]) base -= p;    // guards fmod/floor round-off at the lap boundary
  if (len <= 1e-12 * p) {
    // Point force: linear interpolation between the edge's two nodes (consistent nodal force).
    const double h = arc_[k + 1] - arc_[k];
    const double xi = clamp01((s0 - base - arc_[k]) / h);
    visit(k, 1.0 - xi);
    visit((k + 1) % nb, xi);
    return;
  }
  // Uniform traction F/len over [s0, s0+len]: on each edge the consistent nodal forces are the
  // integrals of the two hat functions over the covered part, computed exactly.
  double pos = s0;
  const double end = s0 + len;
  while (pos < end) {
    const double e0 = base + arc_[k], h = arc_[k + 1] - arc_[k];
    const double a = std::max(pos, e0), b = std::min(end, e0 + h);
    if (b > a) {
      const double xa = (a - e0) / h, xb = (b - e0) / h;
      const double second = 0.5 * h * (xb * xb - xa * xa);
      const double first = h * (xb - xa) - second;
      visit(k, first / len);
      visit((k + 1) % nb, second / len);
    }
    pos = e0 + h;
    if (++k == nb) k = 0, base += p;
  }
}

}  // namespace talus::fem
