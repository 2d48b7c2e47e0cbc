#pragma once
// A rectangular box of four rigid walls around a sample, and the sample itself turned into particles.
#include <array>

#include "dem/generation.hpp"
#include "dem/world.hpp"

namespace talus::protocols {

// Wall indices of a box, in the order make_box_walls returns them.
enum BoxWall : int { kLeft = 0, kRight = 1, kBottom = 2, kTop = 3 };

// Walls enclosing [x0, x1] x [y0, y1], normals pointing inwards.
std::vector<dem::Wall> make_box_walls(double x0, double x1, double y0, double y1);
// Keeps each wall's loaded length equal to the current box side it spans (for wall stresses).
void update_box_lengths(std::vector<dem::Wall>& walls);
double box_width(const std::vector<dem::Wall>& walls);
double box_height(const std::vector<dem::Wall>& walls);

// The generated sample as free particles with ids 0..n-1.
dem::Particles particles_from_sample(const dem::Sample& s, double density, double thickness);

}  // namespace talus::protocols
