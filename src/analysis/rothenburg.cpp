#include "analysis/rothenburg.hpp"

#include <cmath>
#include <numbers>

namespace talus::analysis {

Stress2 rothenburg_stress(std::span<const BranchForce> terms, double area_m2, double thickness_m) {
  Stress2 s;
  for (const BranchForce& c : terms) {
    s.xx += c.force.x * c.branch.x;
    s.yy += c.force.y * c.branch.y;
    s.xy += 0.5 * (c.force.x * c.branch.y + c.force.y * c.branch.x);
  }
  const double v = area_m2 * thickness_m;
  s.xx /= v;
  s.yy /= v;
  s.xy /= v;
  return s;
}

std::vector<BranchForce> branch_forces(const dem::World& w, RothenburgTerms which) {
  const dem::Particles& p = w.particles();
  std::vector<BranchForce> out;
  out.reserve(w.contacts().size() + w.wall_contacts().size());
  for (const dem::Contact& c : w.contacts()) out.push_back({p.position[c.j] - p.position[c.i], c.force});
  if (which == RothenburgTerms::kParticlesAndWalls) {
    for (const dem::WallContact& c : w.wall_contacts())
      out.push_back({c.geom.point - p.position[c.i], -c.force});
  }
  return out;
}

Stress2 rothenburg_stress(const dem::World& w, double box_area_m2, RothenburgTerms which) {
  const std::vector<BranchForce> terms = branch_forces(w, which);
  return rothenburg_stress(terms, box_area_m2, w.params().thickness);
}

Stress2 wall_boundary_stress(const dem::World& w, double box_area_m2, Vec2 centre) {
  std::vector<BranchForce> terms;
  terms.reserve(w.wall_contacts().size());
  for (const dem::WallContact& c : w.wall_contacts()) terms.push_back({c.geom.point - centre, -c.force});
  return rothenburg_stress(terms, box_area_m2, w.params().thickness);
}

double void_ratio(double total_area_m2, double solids_area_m2) {
  return solids_area_m2 > 0.0 ? (total_area_m2 - solids_area_m2) / solids_area_m2 : 0.0;
}

double void_ratio(double total_area_m2, std::span<const double> particle_areas_m2) {
  double solids = 0.0;
  for (double a : particle_areas_m2) solids += a;
  return void_ratio(total_area_m2, solids);
}

StressScalars stress_scalars(double sigma1, double sigma3) {
  StressScalars r;
  r.sigma1 = sigma1;
  r.sigma3 = sigma3;
  r.p = (sigma1 + 2.0 * sigma3) / 3.0;
  r.q = sigma1 - sigma3;
  r.p2d = 0.5 * (sigma1 + sigma3);
  const double sum = sigma1 + sigma3;
  r.sin_phi = sum > 0.0 ? (sigma1 - sigma3) / sum : 0.0;
  return r;
}

StressScalars stress_scalars(const Stress2& s) {
  const Principal pr = principal(s);
  return stress_scalars(pr.sigma1, pr.sigma3);
}

std::optional<double> inertial_number(double strain_rate, double d_mean_m, double density_kg_m3,
                                      double p_pa) {
  if (!(p_pa > 0.0)) return std::nullopt;
  return std::abs(strain_rate) * d_mean_m * std::sqrt(density_kg_m3 / p_pa);
}

double inertial_time(const dem::Particles& particles, double thickness_m, double p_pa) {
  if (!(p_pa > 0.0) || !(thickness_m > 0.0)) return 0.0;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < particles.size_n(); ++i) {
    if (particles.motion[i] != dem::Motion::kFree) continue;
    sum += std::sqrt(particles.mass[i]);
    ++n;
  }
  return n ? sum / static_cast<double>(n) * std::sqrt(4.0 / (std::numbers::pi * thickness_m * p_pa)) : 0.0;
}

}  // namespace talus::analysis
