#pragma once
// A flexible membrane, the lateral boundary of a biaxial sample (docs/method.md): two chains of
// point-mass nodes joined by straight segments run along the sample's sides from the bottom platen to the
// top one. The confining pressure loads every segment on its outer side (p L t along its inward normal, on
// its current length L); an axial spring of small stiffness per segment (a latex sleeve) keeps the nodes
// spread; the end nodes slide on their platen (the walls of World::walls()). Plain data and the membrane's
// own mechanics; its contacts with particles are dem/membrane_contact.
#include <cstdint>
#include <vector>

#include "core/fields.hpp"
#include "core/hash.hpp"
#include "core/vec2.hpp"
#include "dem/walls.hpp"
#include "geometry/polygon.hpp"
#include "geometry/segment_overlap.hpp"

namespace talus::dem {

struct Membrane {
  // The nodes of both chains in one counter-clockwise loop round the sample: the right chain from the
  // bottom platen up, nodes [0, n_right), then the left chain from the top platen down, [n_right, n).
  // Segment k joins node k to node k + 1, except across the platens (k = n_right - 1 and k = n - 1), so the
  // sample lies on the left of every segment and its inward unit normal is perp(x_k+1 - x_k) / L_k. The
  // nodes in this order, closed by the platens, are the sample's outline.
  std::vector<Vec2> position;       // m
  std::vector<Vec2> velocity;       // m/s (at half steps, as the particles')
  std::vector<Vec2> force;          // N: pressure, springs and contact reactions of the last step
  std::vector<double> rest_length;  // m, per segment k (0 at the two platen gaps)
  std::uint32_t n_right = 0;
  double pressure = 0;   // Pa, on the outer side
  double modulus = 0;    // N/m: sheet modulus x sheet thickness E_m t_m; axial force E_m t_m t (L / L0 - 1)
  double damping = 0;    // N s/m: dashpot on the relative velocity of each segment's nodes
  double node_mass = 0;  // kg
  int bottom_wall = 0;   // the platens, indices into World::walls()
  int top_wall = 1;
};

// Every field once, with its name, in the order checkpoints store them (io/binary.hpp).
template <MaybeConst<Membrane> S, class F>
void fields(S& s, F&& f) {
  f("position", s.position);
  f("velocity", s.velocity);
  f("force", s.force);
  f("rest_length", s.rest_length);
  f("n_right", s.n_right);
  f("pressure", s.pressure);
  f("modulus", s.modulus);
  f("damping", s.damping);
  f("node_mass", s.node_mass);
  f("bottom_wall", s.bottom_wall);
  f("top_wall", s.top_wall);
}

// Whether a membrane read back from a file is whole: one velocity, force and rest length per node, and both
// chains of at least two nodes.
inline bool is_consistent(const Membrane& m) {
  const std::size_t n = m.position.size();
  return m.velocity.size() == n && m.force.size() == n && m.rest_length.size() == n && m.n_right >= 2 &&
         m.n_right + 2 <= n;
}

// Where and how a membrane is laid: two straight chains at x_left and x_right from y_bottom to y_top, each
// cut into the fewest equal segments no longer than segment_length.
struct MembraneLayout {
  double x_left = 0;
  double x_right = 0;
  double y_bottom = 0;
  double y_top = 0;
  double segment_length = 0;  // m
  double pressure = 0;        // Pa
  double modulus = 0;         // N/m
  double damping = 0;         // N s/m
  double node_mass = 0;       // kg
  int bottom_wall = 0;
  int top_wall = 1;
};
Membrane make_membrane(const MembraneLayout& l);

inline std::size_t node_count(const Membrane& m) {
  return m.position.size();
}
// Whether k (< node_count) is a segment, not one of the two gaps across the platens.
inline bool is_segment(const Membrane& m, std::size_t k) {
  return k + 1 != m.n_right && k + 1 != m.position.size();
}
// The platen a node is tied to (an index into the walls), or -1 for a free node.
int platen_of(const Membrane& m, std::size_t node);

// Contacts of particles with membrane segments are World wall contacts (WallContact::wall) with the codes
// kMembraneWall + k: above every wall index, so that each particle's contacts, sorted by (id, wall), list its
// wall contacts first and then its membrane contacts by segment.
inline constexpr int kMembraneWall = 1 << 24;
inline bool is_membrane_code(int wall) {
  return wall >= kMembraneWall;
}
inline std::size_t segment_of(int wall) {
  return static_cast<std::size_t>(wall - kMembraneWall);
}

// The geometry of a membrane's current configuration the contact search needs (rebuilt every step): the
// region behind each segment (geometry/segment_overlap.hpp; bisectors between consecutive segments, square
// ends at the platens; normal (0, 0) for a gap or a segment of zero length) and the bounding box of each
// chain's nodes (0: right, 1: left).
struct MembraneFrame {
  std::vector<SegmentRegion> region;
  Aabb box[2];
  // The segments by height, for the search: with s = y along the right chain and -y along the left one
  // (increasing along each chain as it is laid), per segment k the largest s of any segment of its chain up
  // to k (reach_up) and the smallest of any from k on (reach_down). Both are non-decreasing along a chain
  // whatever its shape, so two binary searches bound the segments that reach a band of s.
  std::vector<double> reach_up;
  std::vector<double> reach_down;
};
void frame_membrane(const Membrane& m, MembraneFrame& f);

// Axial spring force of segment k, N, tension positive: E_m t_m t max(L / L0 - 1, 0) (tension only), t the
// out-of-plane thickness.
double axial_force(const Membrane& m, std::size_t k, double thickness);

// The membrane's own loads of a step, replacing the last step's: on each segment the pressure p t perp(e)
// (e = x_k+1 - x_k; that is p L t along the inward normal), half on each node, the axial spring and the
// dashpot c (v_k+1 - v_k).
void own_loads(Membrane& m, double thickness);
// Where a point falls along segment k, w in [0, 1] (0 at node k): the lever rule's share of node k + 1.
double lever(const Membrane& m, std::size_t k, Vec2 at);
// The velocity of segment k at a point (the nodes' velocities interpolated by the lever rule).
Vec2 segment_velocity(const Membrane& m, std::size_t k, Vec2 at);
// Adds to the nodes of segment k the reaction of a contact force on a particle (the force of the
// membrane on it) acting at `at`: -force, shared by the lever rule.
void add_reaction(Membrane& m, std::size_t k, Vec2 at, Vec2 force_on_particle);
// Integrates the nodes over one step of length dt with the particles' scheme (semi-implicit Euler), without
// local damping: Cundall's damping, which acts against a node's velocity, would drag on the membrane as it
// moves out with a dilating sample (a tenth of the confining pressure in a fast shear); the dashpot
// between nodes damps their vibration instead, with internal forces that add up to nothing on the
// membrane. The end nodes stay on their platens (already moved this step), with the platen's normal
// velocity, and slide along them with their inner neighbours; no node passes a platen.
void integrate_membrane(Membrane& m, double dt, const std::vector<Wall>& walls);

// Adds every state variable to a hash (World::state_hash).
void hash_membrane(const Membrane& m, StateHash& h);

}  // namespace talus::dem
