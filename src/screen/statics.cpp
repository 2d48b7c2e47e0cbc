// The breakage screen's statics level (the proof is in statics.hpp).
#include "screen/statics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace talus::screen {
namespace {

using fem::spread;

// The tie's nodal forces: +e over the first pin's patch, -e over the second's, e the unit vector from
// the first patch mean to the second. False when the means are closer than 1e-9 of the body's size.
bool tie_of(const fem::BodyModel& model, const fem::LoadCase& lc, std::vector<double>& tie, Vec2& e) {
  const int p1 = lc.constraints[0].patch, p2 = lc.constraints[2].patch;
  const Vec2 d = lc.patches[p2].mean - lc.patches[p1].mean;
  const double len = length(d);
  if (!(len > 1e-9 * model.sqrt_area())) return false;
  e = d / len;
  tie.assign(2 * static_cast<std::size_t>(model.n_boundary()), 0.0);
  spread(lc, p1, e, tie);
  spread(lc, p2, -e, tie);
  return true;
}

// Loads plus one statically admissible set of pin reactions (docs/screen.md, "Level 2", point 1;
// particular_reactions).
void loads_and_particular_reactions(const fem::LoadCase& lc, Vec2 e, std::vector<double>& f) {
  Vec2 total{};
  double moment = 0.0;  // about the origin, N m
  for (const auto& ld : lc.loads) {
    spread(lc, ld.patch, ld.force, f);
    total += ld.force;
    moment += cross(lc.patches[ld.patch].mean, ld.force);
  }
  const int p1 = lc.constraints[0].patch, p2 = lc.constraints[2].patch;
  const Vec2 m1 = lc.patches[p1].mean;
  const double len = length(lc.patches[p2].mean - m1);
  const PinReactions r = particular_reactions(m1, e, len, total, moment);
  spread(lc, p1, r.first, f);
  spread(lc, p2, r.second, f);
}

}  // namespace

double equilibrated_flexibility_bound(const fem::BodyModel& model) {
  // P D P with P the orthogonal projector onto the self-equilibrated nodal force vectors (orthogonal to
  // the rigid motions: the two translations and the rotation (-y, x) at each boundary node), then its
  // largest eigenvalue. The symmetric eigensolver is backward stable (error ~ eps |PDP|_2), so 1e-10
  // |PDP|_F on top covers it and the rounding of forming P D P many times over.
  if (!model.has_influence()) return 0.0;
  const int nb = model.n_boundary();
  const int m = 2 * nb;
  const auto xy = model.boundary().nodes();
  Eigen::MatrixXd rigid = Eigen::MatrixXd::Zero(m, 3);
  for (int k = 0; k < nb; ++k) {
    rigid(2 * k, 0) = 1.0;
    rigid(2 * k + 1, 1) = 1.0;
    rigid(2 * k, 2) = -xy[k].y;
    rigid(2 * k + 1, 2) = xy[k].x;
  }
  const Eigen::MatrixXd q = rigid.householderQr().householderQ() * Eigen::MatrixXd::Identity(m, 3);
  const Eigen::Map<const Eigen::MatrixXd> d(model.influence().flexibility_matrix().data(), m, m);
  const Eigen::MatrixXd dq = d * q;
  // P D P = D - Q (Q^T D) - (D Q) Q^T + Q (Q^T D Q) Q^T, with D symmetrised (it is, up to rounding).
  Eigen::MatrixXd pdp = 0.5 * (d + d.transpose());
  pdp -= q * dq.transpose() + dq * q.transpose();
  pdp += q * (q.transpose() * dq) * q.transpose();
  pdp = 0.5 * (pdp + pdp.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(pdp, Eigen::EigenvaluesOnly);
  return std::max(eig.eigenvalues().maxCoeff(), 0.0) + 1e-10 * pdp.norm();
}

void boundary_displacements(const fem::BodyModel& model, const std::vector<double>& f,
                            std::vector<double>& u) {
  const std::size_t m = 2 * static_cast<std::size_t>(model.n_boundary());
  u.assign(m, 0.0);
  // D is symmetric: what f_j contributes is column j of D, contiguous.
  for (std::size_t j = 0; j < m; ++j) {
    if (f[j] == 0.0) continue;
    const double* col = model.influence().flexibility(static_cast<int>(j)).data();
    for (std::size_t i = 0; i < m; ++i) u[i] += f[j] * col[i];
  }
}

bool two_pins(const fem::LoadCase& lc) {
  if (lc.inertia || lc.constraints.size() != 4) return false;
  const auto& c = lc.constraints;
  const Vec2 x{1.0, 0.0}, y{0.0, 1.0};
  return c[0].patch == c[1].patch && c[2].patch == c[3].patch && c[0].patch != c[2].patch &&
         c[0].direction == x && c[1].direction == y && c[2].direction == x && c[3].direction == y;
}

void remember_pins(const fem::BodyModel& model, const fem::LoadCase& lc, const std::vector<double>& gb,
                   PinnedReference& ref) {
  Vec2 e;
  ref.valid = two_pins(lc) && tie_of(model, lc, ref.tie, e);
  if (!ref.valid) return;
  if (ref.flex_bound == 0.0) ref.flex_bound = equilibrated_flexibility_bound(model);
  boundary_displacements(model, ref.tie, ref.tie_disp);
  boundary_displacements(model, gb, ref.force_disp);
  ref.tie_work = 0.0;
  ref.tie_energy = 0.0;
  for (std::size_t i = 0; i < gb.size(); ++i) {
    ref.tie_work += ref.tie[i] * ref.force_disp[i];
    ref.tie_energy += ref.tie[i] * ref.tie_disp[i];
  }
  ref.nodes.clear();
  for (std::size_t k = 0; 2 * k < gb.size(); ++k)
    if (gb[2 * k] != 0.0 || gb[2 * k + 1] != 0.0 || ref.tie[2 * k] != 0.0 || ref.tie[2 * k + 1] != 0.0)
      ref.nodes.push_back(static_cast<int>(k));
  ref.valid = ref.tie_energy > 0.0 && ref.flex_bound > 0.0;
}

bool tie_bound(const fem::BodyModel& model, const Bounds& bounds, const fem::LoadCase& lc,
               const std::vector<double>& f_ref, const PinnedReference& ref, StaticsScratch& ws,
               double& b_max, double& scale) {
  Vec2 e;
  std::vector<double>&f = ws.f, &tie = ws.tie;
  if (!ref.valid || !two_pins(lc) || !tie_of(model, lc, tie, e)) return false;
  const std::size_t m = tie.size();
  f.assign(m, 0.0);
  loads_and_particular_reactions(lc, e, f);
  // Every other node has f~, T^ and f_r zero: their terms vanish.
  ws.mark.resize(m / 2, 0);
  for (int k : ref.nodes) ws.mark[k] = 1;
  for (const fem::PatchEntry& en : lc.entries) ws.mark[en.bnode] = 1;
  // Compacted without a branch per node (the marks come in runs whose ends move from check to check).
  ws.nodes.resize(m / 2);
  std::size_t count = 0;
  for (std::size_t k = 0; 2 * k < m; ++k) {
    ws.nodes[count] = static_cast<int>(k);
    count += ws.mark[k];
    ws.mark[k] = 0;
  }
  ws.nodes.resize(count);
  // Point 3: a0 + t a1 = the first three terms of <T^, f~> with t the tie amount added to f; `size` sums
  // their magnitudes for the rounding allowance.
  double a0 = ref.tie_work, a1 = 0.0, du = 0.0, dt2 = 0.0, size = std::abs(ref.tie_work);
  for (int k : ws.nodes)
    for (std::size_t i = 2 * static_cast<std::size_t>(k); i < 2 * static_cast<std::size_t>(k) + 2; ++i) {
      const double dt = tie[i] - ref.tie[i];
      const double t1 = ref.tie_disp[i] * (f[i] - f_ref[i]), t2 = dt * ref.force_disp[i];
      a0 += t1 + t2;
      a1 += ref.tie_disp[i] * tie[i];
      du += dt * ref.tie_disp[i];
      dt2 += dt * dt;
      size += std::abs(t1) + std::abs(t2);
    }
  const double energy_low = ref.tie_energy + 2.0 * du;  // <= <T^, T^>
  if (!(energy_low >= 0.5 * ref.tie_energy) || !(a1 > 0.0)) return false;
  const double t = -a0 / a1;
  const auto top = bounds.node_bounds();
  double df2 = 0.0, near = 0.0, spread_tie = 0.0;
  scale = 0.0;
  // ws.change holds |f~_k - f_r,k| until tau_max is known, tie_norm |T^_k|.
  ws.change.resize(ws.nodes.size());
  ws.tie_norm.resize(ws.nodes.size());
  for (std::size_t i = 0; i < ws.nodes.size(); ++i) {
    const int k = ws.nodes[i];
    const double tx = tie[2 * k], ty = tie[2 * k + 1];
    const double fx = f[2 * k] + t * tx, fy = f[2 * k + 1] + t * ty;
    const double dx = fx - f_ref[2 * k], dy = fy - f_ref[2 * k + 1];
    const double tk = std::sqrt(tx * tx + ty * ty);
    const double dk = std::sqrt(dx * dx + dy * dy);
    ws.change[i] = dk;
    ws.tie_norm[i] = tk;
    df2 += dx * dx + dy * dy;
    near += dk * top[k];
    spread_tie += tk * top[k];
    scale += (std::abs(fx) + std::abs(fy) + std::abs(f_ref[2 * k]) + std::abs(f_ref[2 * k + 1])) * top[k];
    size += std::abs(t * ref.tie_disp[2 * k] * tx) + std::abs(t * ref.tie_disp[2 * k + 1] * ty);
  }
  // The residual of the cancellation is rounding: 1e-12 of the terms' magnitudes covers it many times.
  const double work = ref.flex_bound * std::sqrt(dt2) * std::sqrt(df2) + 1e-12 * size;
  // (1 + 1e-9): room for the rounding of the norms and sums above.
  const double tau_max = work / energy_low * (1.0 + 1e-9);
  b_max = near + tau_max * spread_tie;
  scale += tau_max * spread_tie;
  for (std::size_t i = 0; i < ws.nodes.size(); ++i) ws.change[i] += tau_max * ws.tie_norm[i];
  return std::isfinite(b_max) && std::isfinite(scale);
}

}  // namespace talus::screen
