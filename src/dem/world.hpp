#pragma once
// The DEM world: particles, walls, contacts with their history, and the explicit time step.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/fields.hpp"
#include "dem/broad_phase.hpp"
#include "dem/contact.hpp"
#include "dem/membrane.hpp"
#include "dem/params.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace talus::dem {

// A particle-particle contact of the current step. i < j are indices, id_i < id_j their stable ids.
struct Contact {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  std::int64_t id_i = 0;
  std::int64_t id_j = 0;
  ContactGeometry geom;
  double fn = 0;  // normal force magnitude (spring + damping, >= 0), N
  Vec2 ft;        // tangential force on j (history variable), N
  Vec2 force;     // total force on j (on i: -force), N
  bool slipped = false;
};

// A wall-particle contact; the force is the one on the particle. A contact with segment k of the membrane
// is one too, with wall = kMembraneWall + k (dem/membrane.hpp).
struct WallContact {
  std::uint32_t i = 0;
  std::int64_t id = 0;
  int wall = 0;
  ContactGeometry geom;
  double fn = 0;
  Vec2 ft;
  Vec2 force;
  bool slipped = false;
};

// One particle replaced by two fragments (world coordinates, counter-clockwise). The fragments' areas
// must add up to the parent's.
struct Split {
  std::uint32_t parent = 0;  // index of the particle being split
  Polygon a;
  Polygon b;
};

// Ids given to the fragments of one split.
struct SplitIds {
  std::int64_t parent = 0;
  std::int64_t a = 0;
  std::int64_t b = 0;
};

// Velocity field of the kinematic boundary particles: v = diag(exx, eyy) (x - center). A side member of a
// ring (Motion::kKinematicX) is held along its side to its anchor, the point the field has
// carried it to, by a spring of stiffness `tether` (N/m) and a matching dashpot.
struct AffineField {
  Vec2 center;
  double exx = 0;  // 1/s, negative shortens
  double eyy = 0;
  double tether = 0;  // N/m
  Vec2 velocity(Vec2 x) const { return {exx * (x.x - center.x), eyy * (x.y - center.y)}; }
};

// The contacts of one particle (World::contacts_of), by index into World::contacts() and
// World::wall_contacts(): its particle contacts in the list's order, then its wall contacts - the order in
// which a serial loop over the two lists meets them.
struct ParticleContacts {
  std::span<const std::uint32_t> contacts;  // its entries of contacts(), ascending
  std::uint32_t wall_begin = 0;             // its entries of wall_contacts(): [wall_begin, wall_end)
  std::uint32_t wall_end = 0;
};

struct StepStats {
  double kinetic_energy = 0;     // J (free particles, translational + rotational)
  double max_overlap_ratio = 0;  // largest contact depth / smaller particle size
  double coordination = 0;       // (2 particle contacts + wall contacts) / free particles
  // Mean net force on a free particle over the mean contact force (gravity included in the net force):
  // the usual quasi-static measure, small (< 1e-2) when the assembly is in equilibrium.
  double unbalanced_force_ratio = 0;
  std::size_t n_contacts = 0;
  std::size_t n_wall_contacts = 0;
};

// What a checkpoint needs beyond the particles, walls and parameters (which rebuild a World through its
// constructor): the clock, the time step, the boundary field, the membrane and the last step's contacts,
// which hold the tangential spring history. The neighbour list is a cache and is rebuilt.
struct WorldRestart {
  double time = 0;
  std::int64_t step = 0;
  std::int64_t next_id = 0;
  double dt = 0;
  AffineField field;
  std::vector<Contact> contacts;
  std::vector<WallContact> wall_contacts;
  std::optional<Membrane> membrane;
};

// Every field once, with its name, in the order checkpoints store them (io/binary.hpp).
template <MaybeConst<WorldRestart> S, class F>
void fields(S& s, F&& f) {
  f("time", s.time);
  f("step", s.step);
  f("next_id", s.next_id);
  f("dt", s.dt);
  f("field", s.field);
  f("contacts", s.contacts);
  f("wall_contacts", s.wall_contacts);
  f("membrane", s.membrane);
}

class World {
 public:
  World(DemParams params, Particles particles, std::vector<Wall> walls = {});

  // One explicit step of length dt(). Phases: geometry, contacts (broad + narrow phase and contact
  // laws), boundary control, force accumulation and integration. Bit-identical at any thread count.
  void step();

  const DemParams& params() const { return params_; }
  // Contact friction can change between stages (a common way to prepare dense samples is to compact
  // them with reduced friction).
  void set_friction(double mu) { params_.contact.friction = mu; }
  // Friction of particle-wall contacts (< 0: the contact friction).
  void set_wall_friction(double mu) { params_.contact.wall_friction = mu; }
  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const std::vector<Contact>& contacts() const { return contacts_; }
  const std::vector<WallContact>& wall_contacts() const { return wall_contacts_; }
  // Particle i's contacts in the current lists. The first call after a step, a topology change or a
  // restore indexes the lists by particle (O(particles + contacts), dem/contact_view.cpp); later calls
  // are O(1). Not for concurrent first calls.
  ParticleContacts contacts_of(std::uint32_t i) const;
  AffineField& boundary_field() { return field_; }
  // The flexible lateral boundary of a biaxial sample, if it has one (dem/membrane.hpp): its contacts with
  // the particles are wall contacts; it is stepped with the particles.
  const Membrane* membrane() const { return membrane_ ? &*membrane_ : nullptr; }
  // A change of boundary between stages: keeps the walls listed (renumbered 0, 1, ... in that order) and
  // sets the membrane (or none). Last step's contacts with the kept walls are renumbered with them (they
  // hold the tangential history and are what the boundary measures until the next step); those with
  // removed walls or the old membrane are dropped.
  void set_boundary(std::span<const int> keep_walls, std::optional<Membrane> membrane);

  double dt() const { return dt_; }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  std::int64_t next_id() const { return next_id_; }
  std::int64_t take_id() { return next_id_++; }
  // How often the Verlet neighbour list has been rebuilt (for benchmarks and tests).
  std::int64_t neighbour_list_builds() const { return neighbours_.builds; }
  // Pairs in the current neighbour list (each a narrow-phase test per step).
  std::size_t neighbour_pairs() const { return neighbours_.j.size(); }

  // Topology change (breakage), applied after the loop that found it: each parent is replaced by its two
  // fragments, which get new ids, parent id, generation + 1, the parent's spin and the parent's velocity
  // field at their own centroid (v + w x r), so mass and momentum are conserved exactly. Contact
  // histories of the parent pass to the fragment that holds the contact point. The time step is updated.
  std::vector<SplitIds> apply_splits(std::span<const Split> splits);
  // Recomputes dt (and, with mass scaling, the scaled masses) after particles were added or removed.
  void update_time_step();
  // Statistics of the state after the last step (computed on demand; cheap).
  StepStats stats() const;
  // Checkpoint and restart: restore() on a World constructed from the saved particles, walls and
  // params() continues exactly as the saved World would have.
  WorldRestart restart_data() const;
  void restore(WorldRestart r);
  // Hash of every state variable, for determinism tests.
  std::uint64_t state_hash() const;

 private:
  // What one block of particles found in the contact phase, in particle order, and where it goes in the
  // step's contact lists.
  struct BlockContacts {
    std::vector<Contact> contacts;
    std::vector<std::uint32_t> pair;  // neighbour-list pair index of each contact
    std::vector<WallContact> walls;
    std::size_t contact_offset = 0;
    std::size_t wall_offset = 0;
  };
  static constexpr std::uint32_t kNoContact = 0xffffffffU;

  bool refresh_geometry();
  void rebuild_neighbour_list();
  void detect_contacts();
  void detect_pairs_of(std::uint32_t i, BlockContacts& out);
  Vec2 history_of(const Contact& c, std::uint32_t pair) const;
  void detect_walls_of(std::uint32_t i, const ContactParams& cp, BlockContacts& out);
  void sum_wall_loads();
  void step_membrane_loads();
  void control_walls();
  void gather_and_integrate();
  void gather_block(std::size_t b);
  void sum_loads_of(std::uint32_t i);
  void integrate_particle(std::uint32_t i);
  void integrate_side_member(std::uint32_t i);
  void hand_over_histories(const std::vector<SplitIds>& ids, std::span<const Split> splits);

  // contacts_of's index of the contact lists by particle: particle i's entries of contacts_ are
  // by_particle_[by_particle_start_[i] .. by_particle_start_[i + 1]), its wall contacts
  // wall_contacts_[wall_start_[i] .. wall_start_[i + 1]). Built on demand; stale once the lists change.
  struct ContactIndex {
    bool valid = false;
    std::vector<std::uint32_t> by_particle_start, by_particle, wall_start;
  };
  void index_contacts() const;
  mutable ContactIndex index_;

  DemParams params_;
  Particles p_;
  std::vector<Wall> walls_;
  std::optional<Membrane> membrane_;
  MembraneFrame membrane_frame_;  // this step's geometry of the membrane (scratch of the contact phase)
  AffineField field_;
  NormalLawFn normal_law_;
  Grid grid_;
  NeighbourList neighbours_;
  std::vector<Contact> contacts_;
  std::vector<Contact> previous_;
  std::vector<WallContact> wall_contacts_;
  std::vector<WallContact> previous_wall_;
  // Scratch of the parallel phases, rebuilt every step: the particle blocks (bounds, size blocks + 1) and
  // their buffers; the contact of each listed pair (index into contacts_, or kNoContact) and last step's
  // (into previous_), valid for history look-ups while neighbours_.builds == pairs_build_; the start of
  // each particle's wall contacts in wall_contacts_ (size n + 1).
  std::vector<std::uint32_t> block_bounds_;
  std::vector<BlockContacts> blocks_;
  std::vector<std::uint32_t> contact_of_pair_;
  std::vector<std::uint32_t> previous_of_pair_;
  std::int64_t pairs_build_ = -1;
  // For each listed pair apart at its last test, an edge that separated it (geometry/separation.hpp), or
  // kNoSeparation; a cache of the narrow phase (results do not depend on it), valid while
  // neighbours_.builds == separation_build_.
  std::vector<std::int32_t> separation_of_pair_;
  std::int64_t separation_build_ = -1;
  std::vector<std::uint32_t> wall_begin_;
  double dt_ = 0;
  double time_ = 0;
  std::int64_t step_ = 0;
  std::int64_t next_id_ = 0;
};

// Time step of docs/method.md: c * 2 sqrt(m_min / kn) over the free particles.
double critical_time_step(const Particles& p, const DemParams& params);

}  // namespace talus::dem
