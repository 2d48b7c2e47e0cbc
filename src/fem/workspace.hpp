#pragma once
// Per-thread scratch of a body's FE solve and the results of its last solve. Reuse one per thread:
// buffers keep their capacity.
#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <vector>

#include "fem/load_case.hpp"

namespace talus::fem {

enum class SolveStatus {
  kOk,
  kUnbalanced,  // no supports, no inertia and the loads are not self-equilibrated
  kMechanism,   // the supports leave a rigid-body motion free
};

enum class SolvePath { kAuto, kInfluence, kDirect };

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
  std::vector<int> loaded_runs;     // the pinned route: the loaded nodes as DOF runs, begin/end pairs
  std::vector<unsigned char> rows;  // constraint_block_influence: the rows of D v_k it forms (flags, list)
  std::vector<int> row_list;
  std::vector<PatchEntry> support_nodes;  // the pinned route: the supported patches, node by node
  std::vector<int> support_runs;          // their DOFs as runs, begin/end pairs
  std::vector<double> wk;
  std::vector<double> uacc;
  std::vector<double> smooth_tmp;  // stress recovery other than kCompatible
  Eigen::FullPivLU<Eigen::MatrixXd> lu;
};

}  // namespace talus::fem
