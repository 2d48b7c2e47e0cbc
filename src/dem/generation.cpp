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
  // Shelf placement: each particle gets a square slot of side 2 r spacing (r its bounding radius),
  // slots are laid left to right in rows, a row as high as its largest slot. Slots are disjoint and each
  // particle stays inside its slot's inscribed disc, so no two particles overlap. The row width is chosen
  // so the outline has the requested height / width ratio.
  double slot_area = 0.0;
  for (double r : radius) slot_area += 4.0 * r * r * g.spacing * g.spacing;
  const double row_width = std::sqrt(slot_area / g.box_aspect);
  double x = 0.0;
  double y = 0.0;
  double row_h = 0.0;
  for (std::size_t k = 0; k < out.shapes.size(); ++k) {
    const double slot = 2.0 * radius[k] * g.spacing;
    if (x > 0.0 && x + slot > row_width) {
      y += row_h;
      x = 0.0;
      row_h = 0.0;
    }
    // Jitter inside the slot's inscribed disc: |offset| <= slot / 2 - r.
    const double room = std::max(0.5 * slot - radius[k], 0.0) / std::numbers::sqrt2;
    const Vec2 centre{x + 0.5 * slot + rng.uniform(-room, room), y + 0.5 * slot + rng.uniform(-room, room)};
    for (Vec2& v : out.shapes[k]) v += centre;
    x += slot;
    row_h = std::max(row_h, slot);
    out.width = std::max(out.width, x);
  }
  out.height = y + row_h;
  return out;
}

}  // namespace talus::dem
