#include "fem/boundary.hpp"

#include <limits>
#include <stdexcept>

#include "geometry/polygon.hpp"

namespace talus::fem {

Boundary::Boundary(const Mesh& mesh, std::span<const Vec2> polygon) {
  const int nb = static_cast<int>(mesh.boundary.size());
  arc_.assign(nb + 1, 0.0);
  xy_.resize(nb);
  for (int k = 0; k < nb; ++k) {
    xy_[k] = mesh.nodes[mesh.boundary[k]];
    const Vec2 b = mesh.nodes[mesh.boundary[(k + 1) % nb]];
    arc_[k + 1] = arc_[k] + length(b - xy_[k]);
  }
  nodes_per_length_ = nb / perimeter();
  const Polygon ccw = make_ccw(Polygon(polygon.begin(), polygon.end()));
  for (const Vec2 v : ccw)
    for (int k = 0; k < nb; ++k)
      if (xy_[k] == v) {
        corners_.push_back({v, {}, 0.0, arc_[k], 0.0});
        break;
      }
  if (corners_.size() != ccw.size()) throw std::runtime_error("mesh lost a corner of the body");
  const std::size_t nc = corners_.size();
  for (std::size_t k = 0; k < nc; ++k) {
    Corner& c = corners_[k];
    c.edge = corners_[(k + 1) % nc].at - c.at;
    c.length2 = length_squared(c.edge);
    c.run = (k + 1 < nc ? corners_[k + 1].arc : corners_[0].arc + perimeter()) - c.arc;
    coordinate_scale_ = std::max(coordinate_scale_, std::abs(c.at.x) + std::abs(c.at.y));
  }
  coordinate_scale_ += perimeter();
}

// edge_at's rare cases: s (already reduced modulo the perimeter) outside [0, p), fewer than five edges,
// or the last k with arc_[k] <= s outside the window around the proportional guess.
int Boundary::edge_search(double s) const {
  const double p = perimeter();
  const int nb = n();
  if (!(s >= 0.0 && s < p)) {
    const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
    return std::clamp(static_cast<int>(it - arc_.begin()) - 1, 0, nb - 1);
  }
  const double* arc = arc_.data();
  int k = std::min(static_cast<int>(s * nodes_per_length_), nb - 1);
  while (k > 0 && arc[k] > s) --k;
  while (k + 1 < nb && arc[k + 1] <= s) ++k;
  return k;
}

double Boundary::arc_position(Vec2 p) const {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  // The nearest point's arc position, without a branch on which corner's run holds it: every run's
  // candidate is formed and the nearest kept (the first of equals, as "if (d < best)" keeps it).
  KeepSmallest nearest(kNone, 0.0);
  for (const Corner& c : corners_) {
    double s;
    const double d2 = run_distance2(c, p, s);
    nearest.offer(d2, s);
  }
  if (!(nearest.key() < kNone)) return 0.0;  // no corners, or no distance below +inf
  return fmod_positive(nearest.value(), perimeter());
}

Vec2 Boundary::point(double s) const {
  const int k = edge_at(s);
  const double p = perimeter();
  double local = fmod_positive(s, p);
  if (local < 0.0) local += p;
  const double xi = clamp01((local - arc_[k]) / (arc_[k + 1] - arc_[k]));
  const Vec2 a = xy_[k];
  const Vec2 b = xy_[(k + 1) % n()];
  return a + xi * (b - a);
}

Vec2 Boundary::tangent(double s) const {
  const int k = edge_at(s);
  const Vec2 a = xy_[k];
  const Vec2 b = xy_[(k + 1) % n()];
  return normalized(b - a);
}

int Boundary::add_node_patch(LoadCase& lc, int bnode) const {
  const int begin = static_cast<int>(lc.entries.size());
  lc.entries.push_back({bnode, 1.0});
  lc.patches.push_back({begin, begin + 1, xy_[bnode]});
  return static_cast<int>(lc.patches.size()) - 1;
}

int Boundary::add_arc_patch(LoadCase& lc, double s0, double s1) const {
  const int begin = static_cast<int>(lc.entries.size());
  for_each_arc_weight(s0, s1, [&lc](int bnode, double w) { lc.entries.push_back({bnode, w}); });
  Vec2 mean{};
  for (int i = begin; i < static_cast<int>(lc.entries.size()); ++i)
    mean += lc.entries[i].weight * xy_[lc.entries[i].bnode];
  lc.patches.push_back({begin, static_cast<int>(lc.entries.size()), mean});
  return static_cast<int>(lc.patches.size()) - 1;
}

}  // namespace talus::fem
