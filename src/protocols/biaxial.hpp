#pragma once
// The four-stage biaxial test of docs/method.md: compaction, relaxation, isotropic confining and
// shear at constant lateral stress, with a ring of kinematic boundary particles (the reference), four
// rigid walls, or a membrane between two platens (protocols/membrane_boundary.hpp).
#include <optional>
#include <span>
#include <string>

#include "analysis/sample.hpp"
#include "protocols/run.hpp"

namespace talus::protocols {

// Runs the test from `st` (fresh, or restored from a checkpoint); ProtocolState::stage counts the four
// stages from 0.
RunOutcome run_biaxial(const Case& c, dem::World& world, Observer& obs, ProtocolState& st);
// From the start.
RunOutcome run_biaxial(const Case& c, dem::World& world, Observer& obs);

// The boundary ring of a walled sample: the particles that touch a wall or come within `gap_fraction`
// of their own size of one (their nearest vertex, measured along the wall normal). With every particle
// next to a wall taken, the ring has no gap an inner particle could escape through. Returns indices.
inline constexpr double kRingGapFraction = 0.3;
std::vector<std::uint32_t> select_ring(const dem::World& w, double gap_fraction = kRingGapFraction);

// The motion of ring member i of a walled sample: next to a side wall only, a member of the left or right
// side (kKinematicX: the field moves it in x, it is free along y); next to the bottom or the top, or to
// both kinds (a corner), kKinematic.
dem::Motion ring_motion(const dem::World& w, std::uint32_t i, double gap_fraction);

// Turns the walled sample into one bounded by the ring: the ring particles become boundary members at rest
// (side members tethered along their side with stiffness `tether`, N/m), the boundary field is centred on
// the box centre, and the walls are removed.
void switch_to_ring(dem::World& w, std::span<const std::uint32_t> ring, double tether);

// The first free particle (in id order) whose centroid lies outside the sample's outline (the box, the
// hull of the ring members' centroids, or the membrane's polygon), as a message naming it, or empty. A
// particle that leaves the specimen is no longer confined by the pressure the test reports.
std::optional<std::string> find_escape(const dem::World& w);

// What the servo reads from the boundary: its stresses (Pa, compression positive: the mean wall stresses
// of the two wall pairs, or the ring's analysis::boundary_stress) and their immediate stiffnesses, the rate
// at which they grow per unit boundary strain while the inner particles stay put (Pa per unit strain):
//   ring:  K_xx = kn / (A t) sum_c n_x^2 r_x^2,  r = x_ring - centre,
// over the contacts of a ring particle with an inner one (a ring particle moved by du = eps r changes such
// a contact's force by kn (n . du) n; its moment about the centre gives the stress change);
//   walls: K_xx = kn (n_left + n_right) (W / 2) / (2 H t), the same sum with r_x = W / 2 and n_x = 1.
struct BoundaryLoad {
  double sxx = 0;
  double syy = 0;
  double kxx = 0;
  double kyy = 0;
};
BoundaryLoad boundary_load(const dem::World& w, const analysis::SampleOutline& o);

// The boundary strain rate (1/s) that closes `gain` x the gap between `target` and `measured` (Pa) in
// one step of length dt (s) on the stiffness k (Pa per unit strain), capped at max_rate: negative
// (shortening) while the measured compression is below the target. With no stiffness (no contacts) the
// boundary closes in at max_rate.
double servo_strain_rate(double measured, double target, double k, double gain, double dt, double max_rate);

// A proportional-integral servo on a boundary strain rate. The proportional part alone (the rate above)
// leaves a lasting gap whenever the boundary has to keep moving to hold its stress (the lateral boundary
// of a dilating sample in shear): a gap of rate x k x dt / gain, several percent of the confining
// pressure at the usual shear rates. The integral part learns that rate: every step it adds `integral`
// x the proportional rate, so the steady gap vanishes; it is capped at max_rate like the total.
struct Servo {
  double learned_rate = 0;  // 1/s
  double rate(double measured, double target, double k, double gain, double integral, double dt,
              double max_rate);
};

}  // namespace talus::protocols
