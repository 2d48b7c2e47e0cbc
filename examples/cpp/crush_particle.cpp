//                         Talus Example 1: crushing one particle
//
// Compile with: cmake --build --preset release --target crush_particle
//
// Sample runs:  build/bin/crush_particle
//               build/bin/crush_particle 0.05        (the top platen at 5 cm/s)
//
// Description:  One angular rock particle is squeezed between two rigid platens: the floor stays put and
//               the top platen moves down at a constant speed. At every DEM step the particle's contact
//               forces load its own finite element model (a mesh of about 200 constant-strain triangles,
//               built once); the elements are rated by the Hoek-Brown criterion for intact rock, and once
//               the plastic share Rat reaches its critical value the particle splits in two along the
//               line fitted through its plastic elements (docs/method.md and docs/fem.md). The example
//               prints the platen force at the break and the two fragments.
//
//               It shows the library's API as a DEM run uses it: a dem::World of particles and walls,
//               stepped, and a coupling::Crusher that checks it after every step and applies the splits.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "coupling/crusher.hpp"
#include "dem/world.hpp"
#include "geometry/polygon.hpp"

using namespace talus;

int main(int argc, char* argv[]) {
  // 1. The platen speed (m/s), from the command line. The test is quasi-static while the platen moves
  //    much slower than elastic waves cross the particle; 2 cm/s takes a few thousand steps.
  const double speed = argc > 1 ? std::atof(argv[1]) : 0.02;
  if (!(speed > 0.0)) {
    std::fprintf(stderr, "usage: crush_particle [platen speed in m/s, > 0]\n");
    return 2;
  }

  // 2. The particle: a convex polygon in world coordinates (m), about 3 mm across, resting on a vertex so
  //    that the platens load it on two short contacts, as in a point-load test.
  const Polygon shape{{0.0002, -0.0015}, {0.0014, -0.0007}, {0.0016, 0.0006},
                      {0.0004, 0.0015},  {-0.0011, 0.0011}, {-0.0015, -0.0004}};
  const double thickness = 0.01;  // m, out of plane (plane strain)
  const double density = 2500.0;  // kg/m^3
  dem::Particles particles;
  dem::NewParticle np;
  np.shape_world = shape;
  np.id = 0;  // ids are stable: fragments get new ones, and their parent's as parent_id
  dem::append_particle(particles, np, density, thickness);

  // 3. The platens: walls are lines with an inward normal; the floor at the particle's lowest vertex and
  //    the top platen at its highest, moving into the sample (positive velocity) at `speed`.
  double y_min = shape[0].y, y_max = shape[0].y;
  for (const Vec2 v : shape) y_min = std::min(y_min, v.y), y_max = std::max(y_max, v.y);
  dem::Wall floor;
  floor.point = {0.0, y_min};
  floor.normal = {0.0, 1.0};
  dem::Wall platen;
  platen.point = {0.0, y_max};
  platen.normal = {0.0, -1.0};
  platen.velocity = speed;

  // 4. The DEM: linear contact springs (kn, ks in N/m), Coulomb friction, Cundall's local damping for a
  //    quasi-static test; the time step follows from the particle's mass and kn.
  dem::DemParams params;
  params.density = density;
  params.thickness = thickness;
  params.local_damping = 0.7;
  dem::World world(params, std::move(particles), {floor, platen});

  // 5. Breakage: the rock (Hoek-Brown: sigma_c = 300 MPa, m_b = 25, s = 1, a = 0.5), the particle's FE
  //    model (200 elements, plane strain, E = 70 GPa, nu = 0.17), the criterion Rat >= 0.4 and the
  //    comminution limit (no fragment narrower than 0.5 mm). With `paper` supports the weaker of the two
  //    contacts is pinned and the other rolls (docs/fem.md).
  coupling::BreakageConfig breakage;
  breakage.enabled = true;
  breakage.model.elastic.thickness = thickness;
  breakage.model.mesh.target_elements = 200;
  breakage.params.rat_f = 0.4;
  breakage.min_fragment_size = 0.0005;
  coupling::Crusher crusher(breakage);

  // 6. Step and check until the particle breaks: each check gathers the particle's two contact forces,
  //    builds its FE model at the first check, analyses it (the breakage screen skips the analysis while
  //    it can prove that the particle cannot break) and, when it breaks, cuts it and replaces it by its
  //    fragments after the check.
  std::vector<coupling::BreakEvent> events;
  double force = 0.0;  // normal force on the top platen at the last step, N
  const std::int64_t max_steps = 200000;
  while (events.empty() && world.step_count() < max_steps) {
    world.step();
    force = world.walls()[1].normal_force;
    events = crusher.check(world, 0.0);
  }
  if (events.empty()) {
    std::fprintf(stderr, "the particle did not break within %lld steps\n", static_cast<long long>(max_steps));
    return 1;
  }

  // 7. The break: the platen force, compared with the force at which an elastic disc of the same width
  //    would start to fail in tension at its centre (Brazilian test: sigma_t = 2 F / (pi D t)).
  const coupling::BreakEvent& e = events.front();
  const double width = y_max - y_min;
  const double sigma_t = breakage::tensile_strength(breakage.params.rock);
  const double brazilian = -0.5 * std::acos(-1.0) * width * thickness * sigma_t;
  std::printf("broke at step %lld (t = %.3g s, platen moved %.3g um)\n", static_cast<long long>(e.step),
              world.time(), 1e6 * speed * world.time());
  std::printf("platen force at break: %.1f N (first tensile failure of a %.1f mm disc: %.1f N)\n", force,
              1e3 * width, brazilian);
  std::printf("plastic share Rat = %.3f, first plastic element: %s, SF = %.3f\n", e.rat,
              breakage::to_string(e.first_mode), e.first_sf);
  std::printf("breakage line through (%.3f, %.3f) mm along (%.3f, %.3f)\n", 1e3 * e.line_point.x,
              1e3 * e.line_point.y, e.line_direction.x, e.line_direction.y);

  // 8. The fragments: the world now holds them in place of their parent, with new ids.
  const dem::Particles& p = world.particles();
  std::printf("split into %zu fragments (parent id %lld, area %.4f mm^2):\n", p.size_n(),
              static_cast<long long>(e.parent_id), 1e6 * e.area_parent);
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    std::printf("  fragment id %lld: %u vertices, area %.4f mm^2, min Feret width %.3f mm\n",
                static_cast<long long>(p.id[i]), p.count[i], 1e6 * p.area[i], 1e3 * p.size[i]);
  }
  return 0;
}
