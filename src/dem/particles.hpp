#pragma once
// The particle state of the DEM, structure-of-arrays (the step loops stream over it).
// Particle i's vertices are local_vertices[offset[i] .. offset[i] + count[i]) in the body frame (centroid
// at the origin, counter-clockwise); world_vertices holds the same ranges in world coordinates, refreshed
// at the start of each step. Ids are stable and never reused; indices change only when the topology
// changes (breakage), and index order always follows id order.
#include <cstdint>
#include <span>
#include <vector>

#include "core/fields.hpp"
#include "core/vec2.hpp"
#include "geometry/polygon.hpp"

namespace talus::dem {

// How a particle moves. The kinematic kinds are the members of a boundary ring (docs/method.md): they
// follow the world's affine boundary field and do not rotate. A member of the left or right side follows
// it only in x and is free along the side, held to where the field carries it by a soft tether, so that
// two members converging along the shortening side cannot pinch a free particle between them (the bottom
// and top sides lengthen as the sample bulges: their members only diverge, and follow the field).
enum class Motion : std::uint8_t {
  kFree = 0,        // integrated from forces
  kKinematic = 1,   // centroid follows the boundary field (bottom, top and corners of the ring)
  kKinematicX = 2,  // x follows the field (left and right sides), y integrated from forces and the tether
};

// A member of a boundary ring (any kinematic kind).
inline bool is_boundary(Motion m) {
  return m != Motion::kFree;
}

struct Particles {
  // identity
  std::vector<std::int64_t> id;
  std::vector<std::int64_t> parent_id;  // -1 for original particles
  std::vector<int> generation;          // 0 for originals, parent's + 1 for fragments
  std::vector<std::int64_t> origin_id;  // id of the generation-0 ancestor
  // The World's step count when the particle was made (0 for the sample's particles): a fragment is born
  // at the end of the step whose breakage check split its parent.
  std::vector<std::int64_t> birth_step;
  std::vector<Motion> motion;
  // kinematics (SI)
  std::vector<Vec2> position;  // centroid, m
  std::vector<double> angle;   // rad
  std::vector<Vec2> velocity;  // m/s
  std::vector<Vec2> anchor;    // boundary members: where the boundary field has carried the centroid, m
  std::vector<double> omega;   // rad/s
  // loads of the current step
  std::vector<Vec2> force;     // N
  std::vector<double> torque;  // N m
  // properties
  std::vector<double> mass;     // kg (possibly scaled, see DemParams::target_dt)
  std::vector<double> inertia;  // kg m^2 about the centroid
  std::vector<double> area;     // m^2
  std::vector<double> size;     // min Feret width, m
  std::vector<double> radius;   // bounding radius about the centroid, m
  // shape
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> count;
  std::vector<Vec2> local_vertices;
  std::vector<Vec2> world_vertices;

  std::size_t size_n() const { return id.size(); }
  std::span<const Vec2> local(std::size_t i) const { return {local_vertices.data() + offset[i], count[i]}; }
  std::span<const Vec2> world(std::size_t i) const { return {world_vertices.data() + offset[i], count[i]}; }
  Polygon world_polygon(std::size_t i) const {
    auto w = world(i);
    return {w.begin(), w.end()};
  }
};

// Every field once, with its name, in the order checkpoints store them (io/binary.hpp).
template <MaybeConst<Particles> S, class F>
void fields(S& s, F&& f) {
  f("id", s.id);
  f("parent_id", s.parent_id);
  f("generation", s.generation);
  f("origin_id", s.origin_id);
  f("birth_step", s.birth_step);
  f("motion", s.motion);
  f("position", s.position);
  f("angle", s.angle);
  f("velocity", s.velocity);
  f("anchor", s.anchor);
  f("omega", s.omega);
  f("force", s.force);
  f("torque", s.torque);
  f("mass", s.mass);
  f("inertia", s.inertia);
  f("area", s.area);
  f("size", s.size);
  f("radius", s.radius);
  f("offset", s.offset);
  f("count", s.count);
  f("local_vertices", s.local_vertices);
  f("world_vertices", s.world_vertices);
}

struct NewParticle {
  Polygon shape_world;  // counter-clockwise, world coordinates
  std::int64_t id = -1;
  std::int64_t parent_id = -1;
  std::int64_t origin_id = -1;  // -1: itself
  int generation = 0;
  std::int64_t birth_step = 0;
  Vec2 velocity;
  double omega = 0.0;
  Motion motion = Motion::kFree;
};

// Appends a particle: moves its shape to the body frame and computes area, mass, inertia and sizes.
// density in kg/m^3, thickness in m.
void append_particle(Particles& p, const NewParticle& np, double density, double thickness);
// Removes the particles whose flag is set, keeping the order of the others.
void remove_particles(Particles& p, const std::vector<std::uint8_t>& remove);
// Recomputes world_vertices from position and angle for the particles [begin, end) (serial: the step
// splits the particles between threads itself).
void update_world_vertices(Particles& p, std::size_t begin, std::size_t end);

}  // namespace talus::dem
