#pragma once
// A rectangular box of four rigid walls around a sample, and the sample itself turned into particles.
#include <array>
#include <functional>

#include "dem/generation.hpp"
#include "dem/world.hpp"
#include "protocols/state.hpp"

namespace talus::protocols {

// Wall indices of a box, in the order make_box_walls returns them.
enum BoxWall : int { kLeft = 0, kRight = 1, kBottom = 2, kTop = 3 };

// Walls enclosing [x0, x1] x [y0, y1], normals pointing inwards.
std::vector<dem::Wall> make_box_walls(double x0, double x1, double y0, double y1);
// Keeps each wall's loaded length equal to the current box side it spans (for wall stresses).
void update_box_lengths(std::vector<dem::Wall>& walls);
double box_width(const std::vector<dem::Wall>& walls);
double box_height(const std::vector<dem::Wall>& walls);

// Isotropic compaction of a box sample to a wall stress (Pa): all walls first move in at `wall_speed`
// (m/s) until the lowest wall stress (smoothed over ~500 steps) reaches `servo_from` x target (collisions of
// a loose sample with a servo wall would give stress spikes that stall a servo), then every wall is
// servo-controlled. Steps until every wall stress is within `tolerance` of the target and the assembly is in
// equilibrium (unbalanced force ratio below `max_unbalanced`), or max_steps; returns the steps.
struct Compaction {
  double target_stress = 1e6;
  double wall_speed = 0.5;
  double servo_from = 0.5;
  double tolerance = 0.01;
  double max_unbalanced = 0.01;
  double servo_max_speed = 0.2;
  std::int64_t max_steps = 200000;
};
// `after_step`, if given, is called at the end of every step (e.g. to write the history of the stage);
// when it returns false the compaction stops there and compact_box returns -1 (an interrupted run).
std::int64_t compact_box(dem::World& w, const Compaction& c, const std::function<bool()>& after_step = {});

// The same, resumable: `st` (fresh, or from a checkpoint taken in `after_step`) carries the stage from one
// step to the next. Returns true when the compaction is complete (target or max_steps), false when
// after_step asked to stop. Whether it is complete is decided before each step from the world and `st`
// alone, so a resumed run decides as the uninterrupted one did. `step`, if given, takes each step instead
// of World::step (a protocol's Stepper, which may also check breakage).
bool compact_box(dem::World& w, const Compaction& c, CompactionState& st,
                 const std::function<bool()>& after_step, const std::function<void()>& step = {});

// The generated sample as free particles with ids 0..n-1.
dem::Particles particles_from_sample(const dem::Sample& s, double density, double thickness);

}  // namespace talus::protocols
