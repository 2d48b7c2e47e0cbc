#include "analysis/particle_motion.hpp"

#include <algorithm>

namespace talus::analysis {
namespace {

// Index of `id` in the sorted ids, or -1.
std::ptrdiff_t find(const std::vector<std::int64_t>& ids, std::int64_t id) {
  const auto it = std::lower_bound(ids.begin(), ids.end(), id);
  return it != ids.end() && *it == id ? it - ids.begin() : -1;
}

void insert(MotionReference& r, std::int64_t id, Vec2 centroid, double angle) {
  const auto k = std::lower_bound(r.id.begin(), r.id.end(), id) - r.id.begin();
  r.id.insert(r.id.begin() + k, id);
  r.centroid.insert(r.centroid.begin() + k, centroid);
  r.angle.insert(r.angle.begin() + k, angle);
}

}  // namespace

MotionReference motion_reference(const dem::Particles& p) {
  MotionReference r;
  r.id = p.id;
  r.centroid = p.position;
  r.angle = p.angle;
  return r;
}

void inherit_reference(MotionReference& r, const dem::Particles& p, std::int64_t parent, double parent_angle,
                       std::int64_t child_a, std::int64_t child_b) {
  const std::ptrdiff_t k = find(r.id, parent);
  const std::ptrdiff_t a = find(p.id, child_a);
  const std::ptrdiff_t b = find(p.id, child_b);
  if (k < 0 || a < 0 || b < 0) return;
  const Vec2 ref = r.centroid[k];
  const double turned = parent_angle - r.angle[k];  // the parent's rotation since its reference
  r.id.erase(r.id.begin() + k);
  r.centroid.erase(r.centroid.begin() + k);
  r.angle.erase(r.angle.begin() + k);
  const double area = p.area[a] + p.area[b];
  const Vec2 at_split = (p.area[a] * p.position[a] + p.area[b] * p.position[b]) / area;
  for (const std::ptrdiff_t c : {a, b})
    insert(r, p.id[c], ref + (p.position[c] - at_split), p.angle[c] - turned);
}

ParticleMotion motion_since(const MotionReference& r, const dem::Particles& p) {
  ParticleMotion m;
  m.displacement.assign(p.size_n(), Vec2{});
  m.rotation.assign(p.size_n(), 0.0);
  // Both id lists are sorted: one merge pass.
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    while (k < r.id.size() && r.id[k] < p.id[i]) ++k;
    if (k == r.id.size()) break;
    if (r.id[k] != p.id[i]) continue;
    m.displacement[i] = p.position[i] - r.centroid[k];
    m.rotation[i] = p.angle[i] - r.angle[k];
  }
  return m;
}

}  // namespace talus::analysis
