#include "dem/walls.hpp"

#include <algorithm>

namespace talus::dem {

double servo_velocity(const Wall& w, double thickness, double kn, double dt) {
  const double gap = w.target_stress - wall_stress(w, thickness);
  const double nc = std::max(w.n_contacts, 1);
  const double v = w.servo_alpha * gap * w.length * thickness / (kn * nc * dt);
  return std::clamp(v, -w.max_speed, w.max_speed);
}

}  // namespace talus::dem
