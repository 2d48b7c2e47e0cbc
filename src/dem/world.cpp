#include "dem/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/assert.hpp"
#include "core/hash.hpp"
#include "dem/blocks.hpp"
#include "dem/membrane_contact.hpp"
#include "geometry/separation.hpp"

namespace talus::dem {
namespace {

// Velocity of the material point x of particle i.
inline Vec2 point_velocity(const Particles& p, std::size_t i, Vec2 x) {
  return p.velocity[i] + cross(p.omega[i], x - p.position[i]);
}

// The contact laws of docs/method.md on one contact (particle-particle or wall): normal spring plus viscous
// damping (never attractive), tangential spring capped by Coulomb, total force on the second body.
template <class C>
void apply_contact_laws(C& c, NormalLawFn law, const ContactParams& cp, Vec2 ft_old, Vec2 v_rel, double m_eff,
                        double dt) {
  const double fn_spring = law(c.geom, cp);
  c.fn = std::max(fn_spring + normal_damping(c.geom.normal, v_rel, m_eff, cp), 0.0);
  c.ft = tangential_force(ft_old, c.geom.normal, v_rel, dt, fn_spring, cp, &c.slipped);
  c.force = c.fn * c.geom.normal + c.ft;
}

bool key_less(std::int64_t a0, std::int64_t a1, std::int64_t b0, std::int64_t b1) {
  return a0 < b0 || (a0 == b0 && a1 < b1);
}

}  // namespace

double critical_time_step(const Particles& p, const DemParams& params) {
  double m_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] != Motion::kKinematic) m_min = std::min(m_min, p.mass[i]);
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
  return {time_, step_, next_id_, dt_, field_, contacts_, wall_contacts_, membrane_};
}

void World::restore(WorldRestart r) {
  time_ = r.time;
  step_ = r.step;
  next_id_ = r.next_id;
  dt_ = r.dt;
  field_ = r.field;
  contacts_ = std::move(r.contacts);
  wall_contacts_ = std::move(r.wall_contacts);
  membrane_ = std::move(r.membrane);
  previous_.clear();
  previous_wall_.clear();
  neighbours_ = {};
  pairs_build_ = -1;
  separation_build_ = -1;
  index_.valid = false;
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
  index_.valid = false;  // the contact lists are rebuilt below
  // 1. Geometry of this step's configuration; the neighbour list is rebuilt once a particle moved too far.
  if (refresh_geometry()) rebuild_neighbour_list();
  // 2. Contacts: exact narrow phase and contact laws on the listed pairs and the walls, per block of
  //    particles (parallel).
  detect_contacts();
  // 3. Boundary control: wall loads (and the membrane's node loads) in contact order, then servo walls
  //    pick their speed from the stress they just measured.
  sum_wall_loads();
  step_membrane_loads();
  control_walls();
  // 4. Contacts gathered in particle order; each particle's force and torque summed in the order of a
  //    serial loop over the contacts (bit-identical at any thread count), then integrated (parallel).
  gather_and_integrate();
  time_ += dt_;
  ++step_;
}

bool World::refresh_geometry() {
  const std::size_t n = p_.size_n();
  const bool resized = neighbours_.ids.size() != n;
  const int nb = omp_get_max_threads();
  bool moved = false;
  // One pass over the particles for both: the world vertices and the Verlet list's displacement check.
#pragma omp parallel num_threads(nb) reduction(|| : moved)
  for_my_blocks(nb, [&](int b) {
    const std::size_t lo = even_bound(n, b, nb);
    const std::size_t hi = even_bound(n, b + 1, nb);
    update_world_vertices(p_, lo, hi);
    if (!resized) moved = moved_beyond_skin(p_, neighbours_, lo, hi) || moved;
  });
  return resized || moved;
}

void World::rebuild_neighbour_list() {
  // Verlet skin: a tenth of the smallest bounding radius, so the list stays short and is rebuilt only
  // after a particle has moved by 5 % of the smallest particle's radius.
  double r_min = std::numeric_limits<double>::infinity();
  for (double r : p_.radius) r_min = std::min(r_min, r);
  build_neighbour_list(p_, grid_, neighbours_, std::isfinite(r_min) ? 0.1 * r_min : 0.0);
}

void World::detect_contacts() {
  std::swap(previous_, contacts_);
  std::swap(previous_wall_, wall_contacts_);
  std::swap(previous_of_pair_, contact_of_pair_);
  const std::size_t n = p_.size_n();
  const int nb = omp_get_max_threads();
  // Blocks of equal work (listed pairs plus particles) rather than equal length; gather_and_integrate
  // places each block's output by the same bounds.
  split_by_work(neighbours_, n, nb, block_bounds_);
  blocks_.resize(static_cast<std::size_t>(nb));
  contact_of_pair_.resize(neighbours_.j.size());
  if (separation_build_ != neighbours_.builds || separation_of_pair_.size() != neighbours_.j.size()) {
    // New pairs: no separating edge known yet. (A stale code could not change a result anyway:
    // separated_by checks it on the current polygons.)
    separation_of_pair_.assign(neighbours_.j.size(), kNoSeparation);
    separation_build_ = neighbours_.builds;
  }
  wall_begin_.resize(n + 1);
  // Walls may have their own friction (lubricated platens of a biaxial test are frictionless).
  ContactParams wall_cp = params_.contact;
  if (wall_cp.wall_friction >= 0.0) wall_cp.friction = wall_cp.wall_friction;
  if (membrane_) frame_membrane(*membrane_, membrane_frame_);
#pragma omp parallel num_threads(nb)
  for_my_blocks(nb, [&](int b) {
    BlockContacts& out = blocks_[static_cast<std::size_t>(b)];
    out.contacts.clear();
    out.pair.clear();
    out.walls.clear();
    for (std::uint32_t i = block_bounds_[b]; i < block_bounds_[b + 1]; ++i) {
      detect_pairs_of(i, out);
      wall_begin_[i] = static_cast<std::uint32_t>(out.walls.size());  // block-local until gathered
      detect_walls_of(i, wall_cp, out);
      // The membrane is a wall with the same friction (test.wall_friction).
      if (membrane_)
        membrane_contacts_of(p_, i, *membrane_, membrane_frame_, wall_cp, dt_, previous_wall_, out.walls);
    }
  });
}

// Contacts of particle i with the listed particles above it, in list order (ascending j).
void World::detect_pairs_of(std::uint32_t i, BlockContacts& out) {
  // A bound on the |coordinates| of particle q's vertices: centroid plus bounding radius (with a little
  // room for the rounding of the rotated vertices).
  auto reach = [this](std::uint32_t q) {
    return std::max(std::abs(p_.position[q].x), std::abs(p_.position[q].y)) + p_.radius[q] * (1.0 + 1e-9);
  };
  const double reach_i = reach(i);
  Overlap ov;
  for (std::uint32_t k = neighbours_.start[i]; k < neighbours_.start[i + 1]; ++k) {
    contact_of_pair_[k] = kNoContact;  // set by gather_block if the pair is in contact
    const std::uint32_t j = neighbours_.j[k];
    // Two boundary members do not interact: the ring is the apparatus (its members may overlap as a side
    // shortens), only its contacts with the sample count.
    if (is_boundary(p_.motion[i]) && is_boundary(p_.motion[j])) continue;
    const double rr = p_.radius[i] + p_.radius[j];
    if (length_squared(p_.position[j] - p_.position[i]) >= rr * rr) continue;
    // A pair apart is usually still apart along last step's separating edge: one cross product per
    // vertex instead of a clip (the outcome is the same: convex_overlap would find no overlap).
    std::int32_t& sep = separation_of_pair_[k];
    if (sep != kNoSeparation && separated_by(p_.world(i), p_.world(j), sep, std::max(reach_i, reach(j))))
      continue;
    if (!convex_overlap(p_.world(i), p_.world(j), ov)) {
      sep = find_separating_edge(p_.world(i), p_.world(j));
      continue;
    }
    sep = kNoSeparation;
    Contact c;
    c.i = i;
    c.j = j;
    c.id_i = p_.id[i];
    c.id_j = p_.id[j];
    c.geom = make_contact_geometry(ov, p_.position[j] - p_.position[i]);
    const Vec2 ft_old = history_of(c, k);
    const Vec2 v_rel = point_velocity(p_, j, c.geom.point) - point_velocity(p_, i, c.geom.point);
    const double m_eff = p_.mass[i] * p_.mass[j] / (p_.mass[i] + p_.mass[j]);
    apply_contact_laws(c, normal_law_, params_.contact, ft_old, v_rel, m_eff, dt_);
    out.contacts.push_back(c);
    out.pair.push_back(k);
  }
}

Vec2 World::history_of(const Contact& c, std::uint32_t pair) const {
  // The previous step's contact of the same pair: through last step's pair map while the neighbour list
  // (hence the pairs and the particle ids) is the same, else by a binary search on the ids. Both find the
  // same contact.
  if (pairs_build_ == neighbours_.builds) {
    const std::uint32_t q = previous_of_pair_[pair];
    return q == kNoContact ? Vec2{} : previous_[q].ft;
  }
  auto it = std::lower_bound(previous_.begin(), previous_.end(), c, [](const Contact& a, const Contact& b) {
    return key_less(a.id_i, a.id_j, b.id_i, b.id_j);
  });
  return it != previous_.end() && it->id_i == c.id_i && it->id_j == c.id_j ? it->ft : Vec2{};
}

void World::detect_walls_of(std::uint32_t i, const ContactParams& cp, BlockContacts& out) {
  if (is_boundary(p_.motion[i])) return;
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
    auto it = std::lower_bound(
        previous_wall_.begin(), previous_wall_.end(), c,
        [](const WallContact& a, const WallContact& b) { return key_less(a.id, a.wall, b.id, b.wall); });
    if (it != previous_wall_.end() && it->id == c.id && it->wall == k) ft_old = it->ft;
    const Vec2 v_rel = point_velocity(p_, i, c.geom.point) - w.velocity * w.normal;
    apply_contact_laws(c, normal_law_, cp, ft_old, v_rel, p_.mass[i], dt_);
    out.walls.push_back(c);
  }
}

void World::sum_wall_loads() {
  for (Wall& w : walls_) {
    w.force = {};
    w.normal_force = 0.0;
    w.n_contacts = 0;
  }
  // Blocks in order: the order of wall_contacts_.
  for (const BlockContacts& blk : blocks_) {
    for (const WallContact& c : blk.walls) {
      if (is_membrane_code(c.wall)) continue;
      Wall& w = walls_[static_cast<std::size_t>(c.wall)];
      w.force -= c.force;
      w.normal_force += c.fn;
      ++w.n_contacts;
    }
  }
}

void World::step_membrane_loads() {
  if (!membrane_) return;
  // Pressure and springs, then the contact reactions serially in contact order (blocks in order).
  own_loads(*membrane_, params_.thickness);
  for (const BlockContacts& blk : blocks_) {
    for (const WallContact& c : blk.walls) {
      if (is_membrane_code(c.wall)) add_reaction(*membrane_, segment_of(c.wall), c.geom.point, c.force);
    }
  }
}

void World::set_boundary(std::span<const int> keep_walls, std::optional<Membrane> membrane) {
  std::vector<Wall> walls;
  std::vector<int> renumber(walls_.size(), -1);
  for (const int k : keep_walls) {
    renumber[static_cast<std::size_t>(k)] = static_cast<int>(walls.size());
    walls.push_back(walls_[static_cast<std::size_t>(k)]);
  }
  std::vector<WallContact> kept;
  for (WallContact c : wall_contacts_) {
    if (is_membrane_code(c.wall) || renumber[static_cast<std::size_t>(c.wall)] < 0) continue;
    c.wall = renumber[static_cast<std::size_t>(c.wall)];
    kept.push_back(c);
  }
  // Sorted by (id, wall) again (keep_walls need not be ascending).
  std::sort(kept.begin(), kept.end(),
            [](const WallContact& a, const WallContact& b) { return key_less(a.id, a.wall, b.id, b.wall); });
  walls_ = std::move(walls);
  wall_contacts_ = std::move(kept);
  membrane_ = std::move(membrane);
}

void World::control_walls() {
  for (Wall& w : walls_) {
    if (w.control == WallControl::kServo) {
      w.velocity = servo_velocity(w, params_.thickness, params_.contact.kn, dt_);
    }
  }
}

void World::gather_and_integrate() {
  const int nb = static_cast<int>(blocks_.size());
  std::size_t n_contacts = 0;
  std::size_t n_wall = 0;
  for (BlockContacts& blk : blocks_) {
    blk.contact_offset = n_contacts;
    blk.wall_offset = n_wall;
    n_contacts += blk.contacts.size();
    n_wall += blk.walls.size();
  }
  contacts_.resize(n_contacts);
  wall_contacts_.resize(n_wall);
  wall_begin_[p_.size_n()] = static_cast<std::uint32_t>(n_wall);
#pragma omp parallel num_threads(nb)
  {
    for_my_blocks(nb, [&](int b) { gather_block(static_cast<std::size_t>(b)); });
    // A particle's sums read contacts that other blocks found.
#pragma omp barrier
    for_my_blocks(nb, [&](int b) {
      for (std::uint32_t i = block_bounds_[b]; i < block_bounds_[b + 1]; ++i) {
        sum_loads_of(i);
        integrate_particle(i);
      }
    });
  }
  pairs_build_ = neighbours_.builds;
  for (Wall& w : walls_) w.point += (dt_ * w.velocity) * w.normal;
  if (membrane_) integrate_membrane(*membrane_, dt_, walls_);
}

void World::gather_block(std::size_t b) {
  const BlockContacts& blk = blocks_[b];
  std::copy(blk.contacts.begin(), blk.contacts.end(),
            contacts_.begin() + static_cast<std::ptrdiff_t>(blk.contact_offset));
  std::copy(blk.walls.begin(), blk.walls.end(),
            wall_contacts_.begin() + static_cast<std::ptrdiff_t>(blk.wall_offset));
  for (std::size_t k = 0; k < blk.pair.size(); ++k) {
    contact_of_pair_[blk.pair[k]] = static_cast<std::uint32_t>(blk.contact_offset + k);
  }
  const auto at = static_cast<std::uint32_t>(blk.wall_offset);
  for (std::uint32_t i = block_bounds_[b]; i < block_bounds_[b + 1]; ++i) wall_begin_[i] += at;
}

void World::sum_loads_of(std::uint32_t i) {
  // The additions of a serial loop over contacts_ (+ force on j, - force on i) and then wall_contacts_,
  // in the same order: contacts are sorted by their lower particle, so i's contacts as the upper particle
  // (by ascending lower particle) come first, then its contacts as the lower one, then its wall contacts.
  Vec2 f{};
  double t = 0.0;
  const Vec2 x = p_.position[i];
  for (std::uint32_t q = neighbours_.below_start[i]; q < neighbours_.below_start[i + 1]; ++q) {
    const std::uint32_t k = contact_of_pair_[neighbours_.below_pair[q]];
    if (k == kNoContact) continue;
    const Contact& c = contacts_[k];
    f += c.force;
    t += cross(c.geom.point - x, c.force);
  }
  for (std::uint32_t q = neighbours_.start[i]; q < neighbours_.start[i + 1]; ++q) {
    const std::uint32_t k = contact_of_pair_[q];
    if (k == kNoContact) continue;
    const Contact& c = contacts_[k];
    f -= c.force;
    t -= cross(c.geom.point - x, c.force);
  }
  for (std::uint32_t k = wall_begin_[i]; k < wall_begin_[i + 1]; ++k) {
    const WallContact& c = wall_contacts_[k];
    f += c.force;
    t += cross(c.geom.point - x, c.force);
  }
  p_.force[i] = f;
  p_.torque[i] = t;
}

void World::integrate_particle(std::uint32_t i) {
  const double dt = dt_;
  if (p_.motion[i] == Motion::kKinematic) {
    p_.velocity[i] = field_.velocity(p_.position[i]);
    p_.omega[i] = 0.0;
    p_.position[i] += dt * p_.velocity[i];
    p_.anchor[i] = p_.position[i];
    return;
  }
  if (p_.motion[i] != Motion::kFree) {
    integrate_side_member(i);
    return;
  }
  Vec2 F = p_.force[i] + p_.mass[i] * params_.gravity;
  double T = p_.torque[i];
  // Cundall's local damping: each component is reduced by alpha |F| against the velocity, measured
  // against rest or against the boundary field at the particle's centroid (DampingFrame).
  const double alpha = params_.local_damping;
  if (alpha > 0.0) {
    Vec2 v = p_.velocity[i];
    if (params_.damping_frame == DampingFrame::kBoundaryField) v -= field_.velocity(p_.position[i]);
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

// A side member of a ring: its anchor moves with the boundary field; in x (its side's normal) the member
// sits on the anchor, in y (along the side) it is integrated from its contact forces plus the tether
// k (anchor - x) - c v_rel with c = 2 sqrt(k m) (critically damped about the anchor's motion, so the tether
// adds no oscillation of its own) and local damping as a free particle's. It does not rotate.
void World::integrate_side_member(std::uint32_t i) {
  const double dt = dt_;
  Vec2& a = p_.anchor[i];
  a += dt * field_.velocity(a);
  const Vec2 v_field = field_.velocity(p_.position[i]);
  const double y = p_.position[i].y;
  const double vy = p_.velocity[i].y;
  const double v_rel = vy - v_field.y;
  const double k = field_.tether;
  double F = p_.force[i].y + k * (a.y - y) - 2.0 * std::sqrt(k * p_.mass[i]) * v_rel;
  const double alpha = params_.local_damping;
  F -= alpha * std::abs(F) * (v_rel > 0.0 ? 1.0 : v_rel < 0.0 ? -1.0 : 0.0);
  const double vy_new = vy + dt * F / p_.mass[i];
  p_.velocity[i] = {v_field.x, vy_new};
  p_.position[i] = {a.x, y + dt * vy_new};
  p_.omega[i] = 0.0;
}

std::vector<SplitIds> World::apply_splits(std::span<const Split> splits) {
  std::vector<SplitIds> ids;
  if (splits.empty()) return ids;
  index_.valid = false;  // particles and contacts are renumbered below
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
      np.birth_step = step_;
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
  pairs_build_ = -1;  // contacts_ is re-sorted by the fragments' ids: the pair map no longer indexes it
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
    double depth = std::numeric_limits<double>::infinity();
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
    if (is_boundary(p_.motion[i])) {
      h.add(p_.anchor[i].x);
      h.add(p_.anchor[i].y);
    }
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
  if (membrane_) hash_membrane(*membrane_, h);
  h.add(time_);
  return h.value();
}

}  // namespace talus::dem
