#pragma once
// The screen's stress bounds of a body (docs/screen.md, point 1): for element e and boundary node k,
// b_ek >= max over unit vectors d of |sigma_e(d at node k)|_2, the spectral norm of the stress that a unit
// force at node k causes in element e when the body's inertia balances it (fem::RelievedStresses). Any
// load set in equilibrium causes the stress sum_k sigma(f_k at node k) of its boundary nodal forces f_k,
// so |sigma_e|_2 <= sum_k |f_k| b_ek. Built from the exact influence data while the model is built.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "fem/relieved_stresses.hpp"

namespace talus::screen {

class Bounds {
 public:
  Bounds() = default;
  explicit Bounds(const fem::RelievedStresses& s);
  // For a BodyModel's constructor (its `on_influence`): fills `b` from the model's exact influence data.
  static std::function<void(const fem::RelievedStresses&)> into(Bounds& b);

  bool empty() const { return levels_.empty(); }
  // Stored node-major and quantised to 16 bits per node: b_ek = scale(k) * column(k)[e], every level
  // rounded up, so each stored bound exceeds the exact one by less than 1/65535 of the node's largest (the
  // screen sums the columns of the few nodes whose force changed, for every element at once: half the
  // memory traffic of single precision).
  std::span<const std::uint16_t> column(int k) const {
    return {&levels_[static_cast<std::size_t>(k) * n_elements_], static_cast<std::size_t>(n_elements_)};
  }
  double scale(int k) const { return scale_[k]; }                        // Pa/N per level
  double bound(int k, int e) const { return scale_[k] * column(k)[e]; }  // b_ek, Pa/N
  // max_e b_ek per boundary node k, Pa/N.
  std::span<const double> node_bounds() const { return node_; }
  std::size_t memory_bytes() const;

 private:
  int n_elements_ = 0;
  std::vector<std::uint16_t> levels_;  // n_b x n_e, node-major
  std::vector<double> scale_;          // n_b
  std::vector<double> node_;           // n_b
};

}  // namespace talus::screen
