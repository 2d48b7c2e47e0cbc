#pragma once
// Final-state result files: particles_final.csv.
#include <string>

#include "dem/world.hpp"

namespace talus::io {

// particles_final.csv: id, parent_id, generation, x, y, angle, area_m2, min_feret_m, n_vertices, vertices
std::string particles_csv(const dem::Particles& p);

}  // namespace talus::io
