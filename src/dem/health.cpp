#include "dem/health.hpp"

#include <cmath>

#include <fmt/format.h>

namespace talus::dem {
namespace {

// Contact depth limits, in sizes (min Feret width) of the smaller particle (health.hpp).
constexpr double kDepthLimit = 0.5;
constexpr double kBoundaryDepthLimit = 1.0;

bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

// The likely cause the state itself shows: the time step against the stiffness and the masses.
std::string cause(const World& w) {
  return fmt::format(
      "time step {:.3g} s too large for kn = {:.3g} N/m and the lightest particle "
      "(lower dem.dt_safety, raise dem.target_dt mass scaling, or lower material.kn)",
      w.dt(), w.params().contact.kn);
}

}  // namespace

std::optional<HealthIssue> check_health(const World& w) {
  const Particles& p = w.particles();
  const std::int64_t step = w.step_count();
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (!finite(p.position[i]) || !finite(p.velocity[i]) || !std::isfinite(p.omega[i]) ||
        !finite(p.force[i])) {
      return HealthIssue{
          step, fmt::format("particle {} has a non-finite position, velocity or force", p.id[i]), cause(w)};
    }
    const double travel =
        (std::hypot(p.velocity[i].x, p.velocity[i].y) + std::abs(p.omega[i]) * p.radius[i]) * w.dt();
    if (travel > 0.25 * p.size[i]) {
      return HealthIssue{
          step,
          fmt::format("particle {} moves {:.3g} m in one step, more than a quarter of its size "
                      "{:.3g} m (runaway kinetic energy)",
                      p.id[i], travel, p.size[i]),
          cause(w)};
    }
  }
  for (const Contact& c : w.contacts()) {
    const double ratio = c.geom.depth / std::min(p.size[c.i], p.size[c.j]);
    const bool boundary = is_boundary(p.motion[c.i]) || is_boundary(p.motion[c.j]);
    if (ratio > (boundary ? kBoundaryDepthLimit : kDepthLimit)) {
      return HealthIssue{step,
                         fmt::format("particles {} and {} overlap by {:.0f} % of the smaller one's size",
                                     c.id_i, c.id_j, 100.0 * ratio),
                         cause(w) + (boundary ? " (or a particle caught between boundary particles)" : "")};
    }
  }
  for (const WallContact& c : w.wall_contacts()) {
    const double ratio = c.geom.depth / p.size[c.i];
    if (ratio > kDepthLimit) {
      const std::string what = is_membrane_code(c.wall)
                                   ? fmt::format("membrane segment {}", segment_of(c.wall))
                                   : fmt::format("wall {}", c.wall);
      return HealthIssue{
          step, fmt::format("particle {} overlaps {} by {:.0f} % of its size", c.id, what, 100.0 * ratio),
          cause(w) + " (or a wall or servo speed too high)"};
    }
  }
  return std::nullopt;
}

}  // namespace talus::dem
