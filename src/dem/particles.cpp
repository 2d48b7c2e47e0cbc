#include "dem/particles.hpp"

#include <cmath>

#include "core/assert.hpp"

namespace talus::dem {

void append_particle(Particles& p, const NewParticle& np, double density, double thickness) {
  const Vec2 c = centroid(np.shape_world);
  const double a = area(np.shape_world);
  p.id.push_back(np.id);
  p.parent_id.push_back(np.parent_id);
  p.origin_id.push_back(np.origin_id >= 0 ? np.origin_id : np.id);
  p.generation.push_back(np.generation);
  p.birth_step.push_back(np.birth_step);
  p.motion.push_back(np.motion);
  p.position.push_back(c);
  p.angle.push_back(0.0);
  p.velocity.push_back(np.velocity);
  p.anchor.push_back(c);
  p.omega.push_back(np.omega);
  p.force.push_back({});
  p.torque.push_back(0.0);
  p.mass.push_back(density * thickness * a);
  p.inertia.push_back(density * thickness * polar_moment(np.shape_world));
  p.area.push_back(a);
  p.size.push_back(min_feret_width(np.shape_world));
  p.radius.push_back(bounding_radius(np.shape_world, c));
  p.offset.push_back(static_cast<std::uint32_t>(p.local_vertices.size()));
  p.count.push_back(static_cast<std::uint32_t>(np.shape_world.size()));
  for (Vec2 v : np.shape_world) {
    p.local_vertices.push_back(v - c);
    p.world_vertices.push_back(v);
  }
  TALUS_ASSERT(p.id.size() < 2 || p.id[p.id.size() - 2] < p.id.back());
}

namespace {
template <class T>
void compact(std::vector<T>& v, const std::vector<std::uint8_t>& remove) {
  std::size_t w = 0;
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (!remove[r]) v[w++] = v[r];
  }
  v.resize(w);
}
}  // namespace

void remove_particles(Particles& p, const std::vector<std::uint8_t>& remove) {
  // Vertex ranges are rebuilt first, since they depend on the old offsets.
  std::vector<Vec2> local;
  std::vector<Vec2> world;
  std::vector<std::uint32_t> offset;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (remove[i]) continue;
    offset.push_back(static_cast<std::uint32_t>(local.size()));
    for (std::uint32_t k = 0; k < p.count[i]; ++k) {
      local.push_back(p.local_vertices[p.offset[i] + k]);
      world.push_back(p.world_vertices[p.offset[i] + k]);
    }
  }
  compact(p.id, remove);
  compact(p.parent_id, remove);
  compact(p.origin_id, remove);
  compact(p.generation, remove);
  compact(p.birth_step, remove);
  compact(p.motion, remove);
  compact(p.position, remove);
  compact(p.angle, remove);
  compact(p.velocity, remove);
  compact(p.anchor, remove);
  compact(p.omega, remove);
  compact(p.force, remove);
  compact(p.torque, remove);
  compact(p.mass, remove);
  compact(p.inertia, remove);
  compact(p.area, remove);
  compact(p.size, remove);
  compact(p.radius, remove);
  compact(p.count, remove);
  p.offset = std::move(offset);
  p.local_vertices = std::move(local);
  p.world_vertices = std::move(world);
}

void update_world_vertices(Particles& p, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    const double c = std::cos(p.angle[i]);
    const double s = std::sin(p.angle[i]);
    const Vec2 x = p.position[i];
    const std::uint32_t o = p.offset[i];
    for (std::uint32_t k = 0; k < p.count[i]; ++k) {
      p.world_vertices[o + k] = rotate(p.local_vertices[o + k], c, s) + x;
    }
  }
}

}  // namespace talus::dem
