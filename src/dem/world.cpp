#include "dem/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/assert.hpp"
#include "core/hash.hpp"

namespace talus::dem {
namespace {

// Velocity of the material point x of particle i.
inline Vec2 point_velocity(const Particles& p, std::size_t i, Vec2 x) {
  return p.velocity[i] + cross(p.omega[i], x - p.position[i]);
}

// Concatenates per-thread buffers in thread order. With schedule(static) thread t owns the t-th
// contiguous block of iterations, so the result is in iteration order whatever the thread count.
template <class T>
void gather(std::vector<std::vector<T>>& parts, std::vector<T>& out) {
  out.clear();
  for (auto& part : parts) out.insert(out.end(), part.begin(), part.end());
}

// The contact laws of METHOD.md 3 on one contact (particle-particle or wall): normal spring plus viscous
// damping (never attractive), tangential spring capped by Coulomb, total force on the second body.
template <class C>
void apply_contact_laws(C& c, NormalLawFn law, const ContactParams& cp, Vec2 ft_old, Vec2 v_rel, double m_eff,
                        double dt) {
  const double fn_spring = law(c.geom, cp);
  c.fn = std::max(fn_spring + normal_damping(c.geom.normal, v_rel, m_eff, cp), 0.0);
  c.ft = tangential_force(ft_old, c.geom.normal, v_rel, dt, fn_spring, cp, &c.slipped);
  c.force = c.fn * c.geom.normal + c.ft;
}

// Runs body(i, this_thread_output) for every particle i in parallel, each thread owning a contiguous block
// of particles (schedule(static)), then concatenates the outputs in thread order: the result is in particle
// order whatever the thread count.
template <class T, class Body>
void parallel_collect(std::ptrdiff_t n, std::vector<std::vector<T>>& parts, std::vector<T>& out,
                      Body&& body) {
  const int nthreads = omp_get_max_threads();
  parts.resize(static_cast<std::size_t>(nthreads));
#pragma omp parallel num_threads(nthreads)
  {
    auto& mine = parts[static_cast<std::size_t>(omp_get_thread_num())];
    mine.clear();
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) body(static_cast<std::uint32_t>(i), mine);
  }
  gather(parts, out);
}

bool key_less(std::int64_t a0, std::int64_t a1, std::int64_t b0, std::int64_t b1) {
  return a0 < b0 || (a0 == b0 && a1 < b1);
}

}  // namespace

double critical_time_step(const Particles& p, const DemParams& params) {
  double m_min = INFINITY;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] == Motion::kFree) m_min = std::min(m_min, p.mass[i]);
  }
  if (!std::isfinite(m_min)) m_min = 1.0;
  return params.dt_safety * 2.0 * std::sqrt(m_min / params.contact.kn);
}

World::World(DemParams params, Particles particles, std::vector<Wall> walls)
    : params_(params), p_(std::move(particles)), walls_(std::move(walls)) {
  normal_law_ = normal_law_fn(params_.contact.normal_law);
  if (params_.contact.normal_law == NormalLaw::kArea && params_.contact.area_ref_length <= 0.0) {
    double sum = 0.0;
    for (double s : p_.size) sum += s;
    params_.contact.area_ref_length = p_.size_n() ? sum / static_cast<double>(p_.size_n()) : 1.0;
  }
  for (std::int64_t id : p_.id) next_id_ = std::max(next_id_, id + 1);
  update_time_step();
}

WorldRestart World::restart_data() const {
  return {time_, step_, next_id_, dt_, field_, contacts_, wall_contacts_};
}

void World::restore(WorldRestart r) {
  time_ = r.time;
  step_ = r.step;
  next_id_ = r.next_id;
  dt_ = r.dt;
  field_ = r.field;
  contacts_ = std::move(r.contacts);
  wall_contacts_ = std::move(r.wall_contacts);
  previous_.clear();
  previous_wall_.clear();
  neighbours_ = {};
}

void World::update_time_step() {
  if (params_.target_dt > 0.0) {
    // Mass scaling: the lightest mass with dt >= target_dt is m = kn (target_dt / (2 c))^2.
    const double r = params_.target_dt / (2.0 * params_.dt_safety);
    const double m_floor = params_.contact.kn * r * r;
    for (std::size_t i = 0; i < p_.size_n(); ++i) {
      const double m_phys = params_.density * params_.thickness * p_.area[i];
      const double m = std::max(m_phys, m_floor);
      p_.inertia[i] *= m / p_.mass[i];
      p_.mass[i] = m;
    }
  }
  dt_ = critical_time_step(p_, params_);
}

void World::step() {
  // 1. Geometry of this step's configuration.
  update_world_vertices(p_);
  // 2. Contacts: broad phase, exact narrow phase, contact laws (parallel, order-preserving).
  detect_particle_contacts();
  detect_wall_contacts();
  // 3. Forces on particles and walls, summed serially in contact order (bit-reproducible).
  accumulate_forces();
  // 4. Boundary control: servo walls pick their speed from the stress they just measured.
  control_walls();
  // 5. Integration of free particles, kinematic boundary particles and walls.
  integrate();
  time_ += dt_;
  ++step_;
}

void World::detect_particle_contacts() {
  // Verlet skin: a tenth of the smallest bounding radius, so the list stays short and is rebuilt only
  // after a particle has moved by 5 % of the smallest particle's radius.
  if (needs_rebuild(p_, neighbours_)) {
    double r_min = INFINITY;
    for (double r : p_.radius) r_min = std::min(r_min, r);
    build_neighbour_list(p_, grid_, neighbours_, std::isfinite(r_min) ? 0.1 * r_min : 0.0);
  }
  std::swap(previous_, contacts_);
  const ContactParams& cp = params_.contact;
  const double dt = dt_;
  parallel_collect(
      static_cast<std::ptrdiff_t>(p_.size_n()), contact_parts_, contacts_,
      [&](std::uint32_t i, std::vector<Contact>& mine) {
        Overlap ov;
        for (std::uint32_t k = neighbours_.start[i]; k < neighbours_.start[i + 1]; ++k) {
          const std::uint32_t j = neighbours_.j[k];
          if (p_.motion[i] == Motion::kKinematic && p_.motion[j] == Motion::kKinematic) continue;
          const double rr = p_.radius[i] + p_.radius[j];
          if (length_squared(p_.position[j] - p_.position[i]) >= rr * rr) continue;
          if (!convex_overlap(p_.world(i), p_.world(j), ov)) continue;
          Contact c;
          c.i = i;
          c.j = j;
          c.id_i = p_.id[i];
          c.id_j = p_.id[j];
          c.geom = make_contact_geometry(ov, p_.position[j] - p_.position[i]);
          // History: the previous step's contact of the same pair (ids), by binary search.
          Vec2 ft_old{};
          auto it = std::lower_bound(
              previous_.begin(), previous_.end(), c,
              [](const Contact& a, const Contact& b) { return key_less(a.id_i, a.id_j, b.id_i, b.id_j); });
          if (it != previous_.end() && it->id_i == c.id_i && it->id_j == c.id_j) ft_old = it->ft;
          const Vec2 v_rel = point_velocity(p_, j, c.geom.point) - point_velocity(p_, i, c.geom.point);
          const double m_eff = p_.mass[i] * p_.mass[j] / (p_.mass[i] + p_.mass[j]);
          apply_contact_laws(c, normal_law_, cp, ft_old, v_rel, m_eff, dt);
          mine.push_back(c);
        }
      });
}

void World::detect_wall_contacts() {
  std::swap(previous_wall_, wall_contacts_);
  wall_contacts_.clear();
  if (walls_.empty()) return;
  // Walls may have their own friction (lubricated platens of a biaxial test are frictionless).
  ContactParams cp = params_.contact;
  if (cp.wall_friction >= 0.0) cp.friction = cp.wall_friction;
  const double dt = dt_;
  parallel_collect(static_cast<std::ptrdiff_t>(p_.size_n()), wall_parts_, wall_contacts_,
                   [&](std::uint32_t i, std::vector<WallContact>& mine) {
                     if (p_.motion[i] == Motion::kKinematic) return;
                     Overlap ov;
                     for (int k = 0; k < static_cast<int>(walls_.size()); ++k) {
                       const Wall& w = walls_[static_cast<std::size_t>(k)];
                       // Quick reject: the bounding circle is entirely on the sample side.
                       if (dot(w.normal, p_.position[i] - w.point) >= p_.radius[i]) continue;
                       if (!halfplane_overlap(p_.world(i), w.point, w.normal, ov)) continue;
                       WallContact c;
                       c.i = i;
                       c.id = p_.id[i];
                       c.wall = k;
                       c.geom = make_contact_geometry(ov, w.normal);
                       c.geom.normal = w.normal;  // a wall pushes along its own normal
                       Vec2 ft_old{};
                       auto it = std::lower_bound(previous_wall_.begin(), previous_wall_.end(), c,
                                                  [](const WallContact& a, const WallContact& b) {
                                                    return key_less(a.id, a.wall, b.id, b.wall);
                                                  });
                       if (it != previous_wall_.end() && it->id == c.id && it->wall == k) ft_old = it->ft;
                       const Vec2 v_rel = point_velocity(p_, i, c.geom.point) - w.velocity * w.normal;
                       apply_contact_laws(c, normal_law_, cp, ft_old, v_rel, p_.mass[i], dt);
                       mine.push_back(c);
                     }
                   });
}

void World::accumulate_forces() {
  const std::size_t n = p_.size_n();
  std::fill(p_.force.begin(), p_.force.end(), Vec2{});
  std::fill(p_.torque.begin(), p_.torque.end(), 0.0);
  for (const Contact& c : contacts_) {
    p_.force[c.j] += c.force;
    p_.force[c.i] -= c.force;
    p_.torque[c.j] += cross(c.geom.point - p_.position[c.j], c.force);
    p_.torque[c.i] -= cross(c.geom.point - p_.position[c.i], c.force);
  }
  for (Wall& w : walls_) {
    w.force = {};
    w.normal_force = 0.0;
    w.n_contacts = 0;
  }
  for (const WallContact& c : wall_contacts_) {
    p_.force[c.i] += c.force;
    p_.torque[c.i] += cross(c.geom.point - p_.position[c.i], c.force);
    Wall& w = walls_[static_cast<std::size_t>(c.wall)];
    w.force -= c.force;
    w.normal_force += c.fn;
    ++w.n_contacts;
  }
  (void)n;
}

void World::control_walls() {
  for (Wall& w : walls_) {
    if (w.control == WallControl::kServo) {
      w.velocity = servo_velocity(w, params_.thickness, params_.contact.kn, dt_);
    }
  }
}

void World::integrate() {
  const auto n = static_cast<std::ptrdiff_t>(p_.size_n());
  const double dt = dt_;
  const double alpha = params_.local_damping;
  const Vec2 g = params_.gravity;
  const AffineField f = field_;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (p_.motion[i] == Motion::kKinematic) {
      const Vec2 r = p_.position[i] - f.center;
      p_.velocity[i] = {f.exx * r.x, f.eyy * r.y};
      p_.omega[i] = 0.0;
      p_.position[i] += dt * p_.velocity[i];
      continue;
    }
    Vec2 F = p_.force[i] + p_.mass[i] * g;
    double T = p_.torque[i];
    // Cundall's local damping: each component is reduced by alpha |F| against the velocity.
    if (alpha > 0.0) {
      const Vec2 v = p_.velocity[i];
      F.x -= alpha * std::abs(F.x) * (v.x > 0.0 ? 1.0 : v.x < 0.0 ? -1.0 : 0.0);
      F.y -= alpha * std::abs(F.y) * (v.y > 0.0 ? 1.0 : v.y < 0.0 ? -1.0 : 0.0);
      const double w = p_.omega[i];
      T -= alpha * std::abs(T) * (w > 0.0 ? 1.0 : w < 0.0 ? -1.0 : 0.0);
    }
    // Semi-implicit (symplectic) Euler: the leapfrog scheme with velocities at half steps.
    p_.velocity[i] += (dt / p_.mass[i]) * F;
    p_.omega[i] += dt * T / p_.inertia[i];
    p_.position[i] += dt * p_.velocity[i];
    p_.angle[i] += dt * p_.omega[i];
  }
  for (Wall& w : walls_) w.point += (dt * w.velocity) * w.normal;
}

std::vector<SplitIds> World::apply_splits(std::span<const Split> splits) {
  std::vector<SplitIds> ids;
  if (splits.empty()) return ids;
  std::vector<std::uint8_t> remove(p_.size_n(), 0);
  std::vector<NewParticle> born;
  for (const Split& s : splits) {
    const std::uint32_t i = s.parent;
    remove[i] = 1;
    SplitIds sid{p_.id[i], take_id(), take_id()};
    for (int k = 0; k < 2; ++k) {
      NewParticle np;
      np.shape_world = k == 0 ? s.a : s.b;
      np.id = k == 0 ? sid.a : sid.b;
      np.parent_id = p_.id[i];
      np.origin_id = p_.origin_id[i];
      np.generation = p_.generation[i] + 1;
      np.motion = p_.motion[i];
      // Rigid-body velocity of the parent at the fragment's centroid: sum m_k v_k = m v exactly, and the
      // spin about the fragments' own centroids plus their orbital motion give back the parent's I w.
      np.omega = p_.omega[i];
      np.velocity = p_.velocity[i] + cross(p_.omega[i], centroid(np.shape_world) - p_.position[i]);
      born.push_back(std::move(np));
    }
    ids.push_back(sid);
  }
  hand_over_histories(ids, splits);
  remove_particles(p_, remove);
  for (const NewParticle& np : born) append_particle(p_, np, params_.density, params_.thickness);
  // Fragments have the parent's mass-scaling status re-evaluated with their own (smaller) areas.
  update_time_step();
  // Re-index the current contact lists (kept as the next step's history) by id.
  auto index_of = [&](std::int64_t id) {
    return static_cast<std::uint32_t>(std::lower_bound(p_.id.begin(), p_.id.end(), id) - p_.id.begin());
  };
  for (Contact& c : contacts_) {
    c.i = index_of(c.id_i);
    c.j = index_of(c.id_j);
  }
  for (WallContact& c : wall_contacts_) c.i = index_of(c.id);
  return ids;
}

void World::hand_over_histories(const std::vector<SplitIds>& ids, std::span<const Split> splits) {
  // The fragment holding a contact point is the one on whose side of the cut the point lies; the
  // signed distance to each fragment's nearest edge line decides (largest, i.e. deepest inside, wins).
  auto inside_depth = [](const Polygon& poly, Vec2 x) {
    double depth = INFINITY;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Vec2 a = poly[k];
      const Vec2 e = poly[(k + 1) % poly.size()] - a;
      depth = std::min(depth, cross(e, x - a) / length(e));
    }
    return depth;
  };
  auto daughter = [&](std::int64_t id, Vec2 x) -> std::int64_t {
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (ids[k].parent != id) continue;
      return inside_depth(splits[k].a, x) >= inside_depth(splits[k].b, x) ? ids[k].a : ids[k].b;
    }
    return id;
  };
  for (Contact& c : contacts_) {
    c.id_i = daughter(c.id_i, c.geom.point);
    c.id_j = daughter(c.id_j, c.geom.point);
    if (c.id_i > c.id_j) {
      // Keep id_i < id_j: swap the roles, so the force on j and the normal from i to j flip sign.
      std::swap(c.id_i, c.id_j);
      c.geom.normal = -c.geom.normal;
      c.ft = -c.ft;
      c.force = -c.force;
    }
  }
  std::sort(contacts_.begin(), contacts_.end(),
            [](const Contact& a, const Contact& b) { return key_less(a.id_i, a.id_j, b.id_i, b.id_j); });
  for (WallContact& c : wall_contacts_) c.id = daughter(c.id, c.geom.point);
  std::sort(wall_contacts_.begin(), wall_contacts_.end(),
            [](const WallContact& a, const WallContact& b) { return key_less(a.id, a.wall, b.id, b.wall); });
}

StepStats World::stats() const {
  StepStats s;
  std::size_t n_free = 0;
  for (std::size_t i = 0; i < p_.size_n(); ++i) {
    if (p_.motion[i] != Motion::kFree) continue;
    ++n_free;
    s.kinetic_energy +=
        0.5 * p_.mass[i] * length_squared(p_.velocity[i]) + 0.5 * p_.inertia[i] * p_.omega[i] * p_.omega[i];
  }
  double net = 0.0;
  for (std::size_t i = 0; i < p_.size_n(); ++i) {
    if (p_.motion[i] == Motion::kFree) net += length(p_.force[i] + p_.mass[i] * params_.gravity);
  }
  double contact_sum = 0.0;
  for (const Contact& c : contacts_) contact_sum += length(c.force);
  for (const WallContact& c : wall_contacts_) contact_sum += length(c.force);
  const double n_all = static_cast<double>(contacts_.size() + wall_contacts_.size());
  if (n_free && contact_sum > 0.0)
    s.unbalanced_force_ratio = (net / static_cast<double>(n_free)) / (contact_sum / n_all);
  for (const Contact& c : contacts_) {
    s.max_overlap_ratio = std::max(s.max_overlap_ratio, c.geom.depth / std::min(p_.size[c.i], p_.size[c.j]));
  }
  for (const WallContact& c : wall_contacts_) {
    s.max_overlap_ratio = std::max(s.max_overlap_ratio, c.geom.depth / p_.size[c.i]);
  }
  s.n_contacts = contacts_.size();
  s.n_wall_contacts = wall_contacts_.size();
  s.coordination =
      n_free ? (2.0 * static_cast<double>(contacts_.size()) + static_cast<double>(wall_contacts_.size())) /
                   static_cast<double>(n_free)
             : 0.0;
  return s;
}

std::uint64_t World::state_hash() const {
  StateHash h;
  for (std::size_t i = 0; i < p_.size_n(); ++i) {
    h.add(p_.id[i]);
    h.add(p_.position[i].x);
    h.add(p_.position[i].y);
    h.add(p_.angle[i]);
    h.add(p_.velocity[i].x);
    h.add(p_.velocity[i].y);
    h.add(p_.omega[i]);
    h.add(p_.force[i].x);
    h.add(p_.force[i].y);
    h.add(p_.torque[i]);
  }
  for (const Contact& c : contacts_) {
    h.add(c.id_i);
    h.add(c.id_j);
    h.add(c.ft.x);
    h.add(c.ft.y);
  }
  for (const Wall& w : walls_) {
    h.add(w.point.x);
    h.add(w.point.y);
    h.add(w.velocity);
  }
  h.add(time_);
  return h.value();
}

}  // namespace talus::dem
