#pragma once
// The options of a body's FE model (fem::BodyModel): mesh, elasticity, stiffness, stress recovery and
// the influence data kept for fast re-analysis. Plain data, free of Eigen, so that case descriptions
// can hold them.
#include "fem/cst.hpp"
#include "fem/mesh.hpp"

namespace talus::fem {

// How an element's stress is recovered from the nodal displacements (a linear map of u in every case, so
// the influence data and the check path keep their form).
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
  // stresses within 1.5 % at 206 elements instead of 4.7 %). false (the default): the plain CST stiffness
  // sum_e t A_e B^T D B. Element stresses are D B u in both cases unless stress_recovery says otherwise.
  bool edge_smoothing = false;
  // Recovery of the element stresses (docs/fem.md; config key fem.stress_recovery): kCompatible is the
  // default; kEdgeMean is the recovery consistent with edge_smoothing (docs/validation.md, the recovery
  // tables).
  StressRecovery stress_recovery = StressRecovery::kCompatible;
  // Precompute the influence data (fem::Influence: stresses and boundary displacements per unit boundary
  // force), so that a new load set costs a few sparse dot products instead of a back-substitution. Without
  // it every analysis runs a sparse back-substitution instead (the "direct" path).
  bool stress_influence = true;
  // How the influence data is stored (fem::Influence): nodal displacements per unit boundary force,
  // recovered into stresses at each analysis, instead of the element stresses themselves (~2.6x smaller,
  // and as fast: the check's loop is memory-bound); in single precision (half the traffic, a relative
  // stress error of ~1e-6, far below any modelling error; accumulation is always in double).
  bool influence_displacement = true;
  bool influence_float = true;
};

}  // namespace talus::fem
