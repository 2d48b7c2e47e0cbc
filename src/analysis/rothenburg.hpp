#pragma once
// The assembly stress tensor of Rothenburg (docs/method.md) and the scalars of the assembly state.
// Pure functions on plain data, with adapters that read a dem::World. No I/O.
#include <optional>
#include <span>
#include <vector>

#include "analysis/measure.hpp"
#include "core/vec2.hpp"
#include "dem/world.hpp"

namespace talus::analysis {

// One term of the Rothenburg sum: a branch vector (m) from a tail body to a head body, and the contact
// force (N) on the head body.
//   particle-particle contact (i, j): tail i, head j, branch = x_j - x_i, force = the force on j
//     (dem::Contact::force);
//   wall contact of particle i: tail i, head the wall at the contact point c, branch = c - x_i, force =
//     the force on the wall (minus dem::WallContact::force, which is the one on the particle).
struct BranchForce {
  Vec2 branch;
  Vec2 force;
};

// sigma_ab = (1 / (A t)) sum_c sym(f_a l_b), compression positive, A the area (m^2) enclosed by the
// boundary, t the thickness (m).
// Sign: a compressive contact pushes the head body away from the tail, along the branch, so f . l > 0 and
// the term is positive (compression positive without a minus sign; the reference writes it the same way, with
// f the force of p on q and l = x_q - x_p). Two particles pressed together along x give sxx = F d / (A t).
// Why the walls enter with l = c - x_i: the mean stress in particle p in equilibrium is
// -(1/V_p) sum_c sym((c - x_p) (x) f_c) (forces on p, compression positive); summing over all particles,
// the two halves of a particle-particle contact combine into one term f_j (x) (x_j - x_i), and a wall
// contact leaves -(c - x_i) (x) f_on_particle = (c - x_i) (x) f_on_wall. With every wall contact included
// the tensor equals the boundary stress (1/V) sum_walls c (x) f_on_wall exactly in static equilibrium
// (net force zero on each particle); without them it misses the particles' halves next to the walls.
Stress2 rothenburg_stress(std::span<const BranchForce> terms, double area_m2, double thickness_m);

enum class RothenburgTerms {
  kParticles,          // particle-particle contacts only
  kParticlesAndWalls,  // plus every wall contact (the sample is loaded by walls)
};

// The terms of a World's current contacts (of its last step).
std::vector<BranchForce> branch_forces(const dem::World& w,
                                       RothenburgTerms which = RothenburgTerms::kParticlesAndWalls);

// rothenburg_stress of a World's contacts, A = box_area_m2 (width x height, from the caller) and
// t = params().thickness.
Stress2 rothenburg_stress(const dem::World& w, double box_area_m2,
                          RothenburgTerms which = RothenburgTerms::kParticlesAndWalls);

// The boundary stress of the walls, (1 / (A t)) sum_wall_contacts sym((c - centre) (x) f_on_wall),
// compression positive: the mean stress the walls impose, wall friction included (centre: e.g. the box
// centre; the result does not depend on it when the wall forces balance). In static equilibrium it equals
// rothenburg_stress(w, A, kParticlesAndWalls). The wall stresses F_n / (L t) of dem::wall_stress are its
// normal components only without wall friction: friction on the side walls changes the mean sigma_yy
// (and the top and bottom walls' friction sigma_xx) by its moment about the centre.
Stress2 wall_boundary_stress(const dem::World& w, double box_area_m2, Vec2 centre);

// Void ratio e = (A - sum A_p) / sum A_p (0 if there are no solids) and specific volume v = 1 + e.
double void_ratio(double total_area_m2, double solids_area_m2);
double void_ratio(double total_area_m2, std::span<const double> particle_areas_m2);
inline double specific_volume(double e) {
  return 1.0 + e;
}

// The stress scalars of docs/method.md / INTERFACE.md history.csv (Pa, compression positive):
// p = (s1 + 2 s3) / 3, q = s1 - s3, p2d = (s1 + s3) / 2, sin phi = (s1 - s3) / (s1 + s3) (0 if s1 + s3 <= 0).
struct StressScalars {
  double sigma1 = 0;
  double sigma3 = 0;
  double p = 0;
  double q = 0;
  double p2d = 0;
  double sin_phi = 0;
};
StressScalars stress_scalars(double sigma1, double sigma3);
StressScalars stress_scalars(const Stress2& s);

// Inertial number I = |strain rate| d_mean sqrt(density / p), strain rate in 1/s, d_mean in m, density in
// kg/m^3 (the particle density, not a scaled one), p in Pa (the caller picks the mean stress, e.g. the
// confining pressure). Empty if p <= 0.
std::optional<double> inertial_number(double strain_rate, double d_mean_m, double density_kg_m3, double p_pa);

// The inertial time of the masses the DEM integrates (mass scaling included), s: the mean over the free
// particles of d_i sqrt(rho_i / p) with d_i = sqrt(4 A_i / pi) the equivalent diameter and
// rho_i = m_i / (A_i t) the particle's own (possibly scaled) density, that is of sqrt(4 m_i / (pi t p)).
// The effective inertial number of a strain rate is |rate| times it; for unscaled discs it is the usual
// I = rate d sqrt(rho / p). 0 if p <= 0 or there is no free particle.
double inertial_time(const dem::Particles& particles, double thickness_m, double p_pa);

}  // namespace talus::analysis
