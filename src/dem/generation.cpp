#include "dem/generation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace talus::dem {

Polygon random_particle_shape(Rng& rng, int n_vertices, double aspect, double size) {
  const double two_pi = 2.0 * std::numbers::pi;
  const double orientation = rng.uniform(0.0, two_pi);
  const double c = std::cos(orientation);
  const double s = std::sin(orientation);
  Polygon shape;
  shape.reserve(static_cast<std::size_t>(n_vertices));
  // Angles k * 2pi/n jittered by up to +-35 % of the pitch: sorted, never coincident, so the points are
  // in convex position on the ellipse and the polygon is convex and counter-clockwise.
  for (int k = 0; k < n_vertices; ++k) {
    const double th = (k + rng.uniform(-0.35, 0.35)) * two_pi / n_vertices;
    shape.push_back(rotate({std::cos(th), aspect * std::sin(th)}, c, s));
  }
  const Vec2 ctr = centroid(shape);
  const double scale = size / min_feret_width(shape);
  for (Vec2& v : shape) v = scale * (v - ctr);
  return shape;
}

double draw_size(Rng& rng, const GenerationParams& g) {
  switch (g.distribution) {
    case SizeDistribution::kUniform:
      return rng.uniform(g.d_min, g.d_max);
    case SizeDistribution::kLogUniform:
      return g.d_min * std::pow(g.d_max / g.d_min, rng.uniform());
    case SizeDistribution::kGradation:
      break;
  }
  // Gradation by mass: the number of particles in a sieve interval is its mass share over the mass of a
  // typical particle of that interval (proportional to d^2 in 2D). Pick an interval by number weight,
  // then a size log-uniformly inside it.
  const auto& gr = g.gradation;
  std::vector<double> weight(gr.size() > 1 ? gr.size() - 1 : 0);
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < gr.size(); ++k) {
    const double mass_share = gr[k + 1].percent_passing - gr[k].percent_passing;
    const double d_mid = std::sqrt(gr[k].size * gr[k + 1].size);
    weight[k] = std::max(mass_share, 0.0) / (d_mid * d_mid);
    total += weight[k];
  }
  double u = rng.uniform() * total;
  std::size_t k = 0;
  while (k + 1 < weight.size() && u >= weight[k]) u -= weight[k++];
  return gr[k].size * std::pow(gr[k + 1].size / gr[k].size, rng.uniform());
}

Sample generate_sample(const GenerationParams& g) {
  Rng rng(g.seed);
  Sample out;
  std::vector<double> radius;
  out.shapes.reserve(static_cast<std::size_t>(g.n_particles));
  for (int k = 0; k < g.n_particles; ++k) {
    const int nv = rng.uniform_int(g.vertices_min, g.vertices_max);
    const double aspect = rng.uniform(g.aspect_min, g.aspect_max);
    const double size = draw_size(rng, g);
    out.shapes.push_back(random_particle_shape(rng, nv, aspect, size));
    radius.push_back(bounding_radius(out.shapes.back(), {}));
  }
  const double r_max = *std::max_element(radius.begin(), radius.end());
  const double pitch = 2.0 * r_max * g.spacing;
  // Columns and rows so that nx * ny >= n with the requested outline aspect (height / width).
  const int nx = std::max(1, static_cast<int>(std::ceil(std::sqrt(g.n_particles / g.box_aspect))));
  const int ny = (g.n_particles + nx - 1) / nx;
  out.width = nx * pitch;
  out.height = ny * pitch;
  for (int k = 0; k < g.n_particles; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const Vec2 cell_centre{(k % nx + 0.5) * pitch, (k / nx + 0.5) * pitch};
    // Jitter inside the cell's inscribed disc: |offset| <= pitch / 2 - r.
    const double room = std::max(0.5 * pitch - radius[kk], 0.0) / std::numbers::sqrt2;
    const Vec2 offset{rng.uniform(-room, room), rng.uniform(-room, room)};
    for (Vec2& v : out.shapes[kk]) v += cell_centre + offset;
  }
  return out;
}

}  // namespace talus::dem
