#pragma once
// The influence data of a body's FE model: for every boundary DOF j (2 k + 0 and 2 k + 1 for the x and y
// force at boundary node k) and each of the three body-force patterns, the response to a unit load
// with the three held DOFs fixed, so that a new load set costs a few dot products instead of a
// back-substitution:
//   the element stresses, or the nodal displacements they are recovered from (the storage is the class's
//   business: BodyModelOptions::influence_displacement and influence_float choose it; every form gives
//   the stresses of a load set to within its precision, and each form always the same bits), and
//   the boundary flexibility D: the boundary displacements per unit boundary force (2 n_b x 2 n_b,
//   symmetric), and those per unit body-force pattern (2 n_b x 3), in double precision.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "fem/recovery.hpp"

namespace talus::fem {

struct Workspace;

class Influence {
 public:
  // The response columns as the model solved for them, in double precision: `stress` 3 n_e per column
  // ([sxx(n_e), syy(n_e), sxy(n_e)], tension positive, Pa/N), `displacement` 2 n_nodes per column (m/N),
  // `flex` 2 n_b per column (m/N); 2 n_b boundary columns, then the 3 patterns'.
  struct Columns {
    std::vector<double> stress, stress_body;
    std::vector<double> displacement, displacement_body;
    std::vector<double> flex, flex_body;
  };

  Influence() = default;
  // Keeps the stresses or the displacements (influence_displacement), in single or double precision
  // (influence_float); takes the flexibility as it is.
  Influence(Columns columns, int n_elements, int n_nodes, int n_boundary, bool displacement, bool single);

  bool empty() const { return flex_.empty(); }
  // The element stresses of the boundary nodal forces ws.gb (N) and the body-force coefficients ws.body
  // (tension positive, into ws.sxx, ws.syy, ws.sxy), recovered by `recovery` where the storage holds
  // displacements.
  void stresses(Workspace& ws, const Recovery& recovery) const;
  // Column j of D (= row j: D is symmetric): the boundary displacements per unit force at boundary DOF j,
  // m/N (2 n_b).
  std::span<const double> flexibility(int j) const {
    return {&flex_[static_cast<std::size_t>(j) * 2 * n_boundary_], 2 * static_cast<std::size_t>(n_boundary_)};
  }
  // All of D, column-major (2 n_b x 2 n_b).
  std::span<const double> flexibility_matrix() const { return flex_; }
  // The boundary displacements per unit coefficient of body-force pattern p (m per N/m^2).
  std::span<const double> body_flexibility(int p) const {
    return {&flex_body_[static_cast<std::size_t>(p) * 2 * n_boundary_],
            2 * static_cast<std::size_t>(n_boundary_)};
  }
  std::size_t memory_bytes() const;

 private:
  void stresses_from_stress_columns(Workspace& ws) const;
  void stresses_from_displacement_columns(Workspace& ws, const Recovery& recovery) const;

  int n_elements_ = 0, n_nodes_ = 0, n_boundary_ = 0;
  bool displacement_ = false;  // columns of nodal displacements (else element stresses)
  // The columns of the storage chosen, one of the two filled; the body patterns' always in double.
  std::vector<double> wide_;
  std::vector<float> narrow_;
  std::vector<double> body_;
  std::vector<double> flex_, flex_body_;
};

}  // namespace talus::fem
