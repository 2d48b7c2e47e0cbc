#include "coupling/body_loads.hpp"

#include <cmath>

namespace talus::coupling {

void append_body_loads(const dem::World& world, std::uint32_t i, std::vector<breakage::ContactLoad>& out) {
  const dem::Particles& p = world.particles();
  const auto& contacts = world.contacts();
  const auto& walls = world.wall_contacts();
  const dem::ParticleContacts view = world.contacts_of(i);
  const double c = std::cos(p.angle[i]), s = -std::sin(p.angle[i]);
  auto local = [&](Vec2 x) { return rotate(x - p.position[i], c, s); };
  auto add = [&](const dem::ContactGeometry& g, Vec2 force) {
    out.push_back({local(g.point), rotate(force, c, s), local(g.zone_a), local(g.zone_b)});
  };
  for (const std::uint32_t k : view.contacts) {
    const dem::Contact& ct = contacts[k];
    add(ct.geom, ct.j == i ? ct.force : -ct.force);  // the force on j; on i its opposite
  }
  for (std::uint32_t k = view.wall_begin; k < view.wall_end; ++k) add(walls[k].geom, walls[k].force);
}

}  // namespace talus::coupling
