#pragma once
// Particle generation and loose placement (docs/method.md).
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "dem/particles.hpp"
#include "geometry/polygon.hpp"

namespace talus::dem {

enum class SizeDistribution { kUniform, kLogUniform, kGradation };

struct GradationPoint {
  double size = 0;             // sieve opening, m
  double percent_passing = 0;  // by mass, 0..100
};

struct GenerationParams {
  int n_particles = 500;
  std::uint64_t seed = 1;
  double d_min = 0.002;  // min Feret width range, m
  double d_max = 0.004;
  int vertices_min = 5;
  int vertices_max = 8;
  double aspect_min = 0.6;  // ellipse minor/major axis ratio
  double aspect_max = 1.0;
  SizeDistribution distribution = SizeDistribution::kUniform;
  std::vector<GradationPoint> gradation;  // used with kGradation: ascending sizes
  double spacing = 1.1;     // grid pitch / largest particle diameter (> 1 keeps particles apart)
  double box_aspect = 1.0;  // height / width of the placement outline
};

// One particle shape: n vertices at sorted, jittered angles on an ellipse of aspect ratio in
// [aspect_min, aspect_max] and random orientation, scaled so that its min Feret width equals `size`.
// Counter-clockwise, centroid at the origin.
Polygon random_particle_shape(Rng& rng, int n_vertices, double aspect, double size);

// A loose, non-overlapping sample: particles in jittered rows filling a rectangle whose lower-left
// corner is the origin. Each particle lies inside the disc inscribed in its own square slot, so none
// overlap.
struct Sample {
  std::vector<Polygon> shapes;  // world coordinates
  double width = 0;             // placement outline, m
  double height = 0;
};
Sample generate_sample(const GenerationParams& g);

// Draws one size (min Feret width) from the requested distribution.
double draw_size(Rng& rng, const GenerationParams& g);

}  // namespace talus::dem
