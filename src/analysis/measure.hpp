#pragma once
// Measurements of an assembly (docs/method.md) used by the history and the pictures.
#include <array>
#include <vector>

#include "analysis/history_row.hpp"
#include "dem/world.hpp"

namespace talus::analysis {

// Symmetric 2D stress (Pa), compression positive.
struct Stress2 {
  double xx = 0;
  double yy = 0;
  double xy = 0;
};

struct Principal {
  double sigma1 = 0;  // largest, Pa
  double sigma3 = 0;  // smallest, Pa
  double theta1 = 0;  // direction of sigma1 from the x axis, rad
};
Principal principal(const Stress2& s);

// Average stress in each particle, sigma_p = -(1 / (A_p t)) sum_c sym((x_c - x_p) (x) f_c), compression
// positive (a compressive contact force points into the particle, against the outward lever arm).
std::vector<Stress2> particle_stresses(const dem::World& w);

// The columns every protocol can fill from the DEM state: step, time, n_particles, coordination,
// kinetic energy, max overlap, dt.
HistoryRow basic_row(const dem::World& w, std::string_view stage);

// Fills sxx, syy, sxy (compression positive), sigma1, sigma3, p, q, p2d and sin phi from a stress tensor.
void add_stress_columns(const Stress2& s, HistoryRow& row);

// Adds the columns of a four-wall box (walls in protocols::BoxWall order): wall stresses as sxx/syy,
// principal values, p, q, p2d, sin phi, void ratio and specific volume. Strains are measured from the
// reference box width w0 and height h0 (m); volumetric strain is dilation positive.
void add_box_columns(const dem::World& w, double w0, double h0, HistoryRow& row);

// Adds n_broken_original, breakage_percent (of n_initial originals) and n_break_events.
void add_breakage_columns(const dem::World& w, int n_initial, std::int64_t n_events, HistoryRow& row);

}  // namespace talus::analysis
