#include "analysis/sample.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/rothenburg.hpp"
#include "geometry/hull.hpp"
#include "geometry/intersection.hpp"

namespace talus::analysis {

namespace {

// The polygon of the nodes; the chains' end nodes lie on the platens, so its two edges across the gaps
// run along them.
SampleOutline membrane_outline(const dem::World& w, const dem::Membrane& m) {
  SampleOutline o;
  o.membrane = true;
  o.hull = m.position;
  const auto& walls = w.walls();
  o.height = dot(walls[static_cast<std::size_t>(m.top_wall)].point -
                     walls[static_cast<std::size_t>(m.bottom_wall)].point,
                 walls[static_cast<std::size_t>(m.bottom_wall)].normal);
  o.area = signed_area(o.hull);
  o.width = o.height > 0.0 ? o.area / o.height : 0.0;
  o.centre = centroid(o.hull);
  return o;
}

}  // namespace

SampleOutline sample_outline(const dem::World& w) {
  if (const dem::Membrane* m = w.membrane()) return membrane_outline(w, *m);
  SampleOutline o;
  const auto& walls = w.walls();
  if (walls.size() >= 4) {
    const double x0 = walls[0].point.x, x1 = walls[1].point.x;
    const double y0 = walls[2].point.y, y1 = walls[3].point.y;
    o.width = x1 - x0;
    o.height = y1 - y0;
    o.area = o.width * o.height;
    o.centre = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
    return o;
  }
  const dem::Particles& p = w.particles();
  Polygon centroids;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (dem::is_boundary(p.motion[i])) centroids.push_back(p.position[i]);
  }
  if (centroids.empty()) return o;
  o.ring = true;
  o.hull = convex_hull(centroids);
  const Aabb box = bounding_box(centroids);
  o.width = box.hi.x - box.lo.x;
  o.height = box.hi.y - box.lo.y;
  o.centre = 0.5 * (box.lo + box.hi);
  o.area = o.hull.size() >= 3 ? area(o.hull) : 0.0;
  return o;
}

double solids_area(const dem::World& w, const SampleOutline& o) {
  const dem::Particles& p = w.particles();
  double solids = 0.0;
  if (!o.ring) {
    for (double a : p.area) solids += a;
    return solids;
  }
  if (o.hull.size() < 3) return 0.0;
  const Aabb hb = bounding_box(o.hull);
  Overlap ov;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    const Vec2 c = p.position[i];
    const double r = p.radius[i];
    // Particles whose bounding circle lies inside the hull's inner box need no clipping: with the ring's
    // near-rectangular hull that is nearly every inner particle. The test is exact only for the box, so a
    // particle is clipped unless its circle is also inside every hull edge.
    bool inside = c.x - r >= hb.lo.x && c.x + r <= hb.hi.x && c.y - r >= hb.lo.y && c.y + r <= hb.hi.y;
    for (std::size_t k = 0; inside && k < o.hull.size(); ++k) {
      const Vec2 a = o.hull[k];
      const Vec2 b = o.hull[(k + 1) % o.hull.size()];
      const Vec2 e = b - a;
      inside = cross(e, c - a) >= r * std::sqrt(dot(e, e));
    }
    if (inside) {
      solids += p.area[i];
    } else if (convex_overlap(p.world(i), o.hull, ov)) {
      solids += ov.area;
    }
  }
  return solids;
}

SampleStress sample_stress(const dem::World& w, const SampleOutline& o) {
  SampleStress s;
  if (!(o.area > 0.0)) return s;
  const std::vector<BranchForce> terms = branch_forces(w, RothenburgTerms::kParticlesAndWalls);
  s.stress = rothenburg_stress(terms, o.area, w.params().thickness);
  double sxx = 0.0, syy = 0.0;
  const dem::Particles& p = w.particles();
  auto add = [&](Vec2 n, Vec2 l) {
    sxx += (n.x * l.x) * (n.x * l.x);
    syy += (n.y * l.y) * (n.y * l.y);
  };
  for (const dem::Contact& c : w.contacts()) add(c.geom.normal, p.position[c.j] - p.position[c.i]);
  for (const dem::WallContact& c : w.wall_contacts()) add(c.geom.normal, c.geom.point - p.position[c.i]);
  const double scale = w.params().contact.kn / (o.area * w.params().thickness);
  s.dxx = scale * sxx;
  s.dyy = scale * syy;
  return s;
}

Stress2 boundary_stress(const dem::World& w, const SampleOutline& o) {
  if (!(o.area > 0.0)) return {};
  if (!o.ring) return wall_boundary_stress(w, o.area, o.centre);
  const dem::Particles& p = w.particles();
  std::vector<BranchForce> terms;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (dem::is_boundary(p.motion[i])) terms.push_back({p.position[i] - o.centre, p.force[i]});
  }
  return rothenburg_stress(terms, o.area, w.params().thickness);
}

BoundaryForces boundary_forces(const dem::World& w) {
  BoundaryForces b;
  const dem::Particles& p = w.particles();
  std::vector<double> interior;
  double syy_boundary = 0.0, syy_all = 0.0;
  for (const dem::Contact& c : w.contacts()) {
    const double term = c.force.y * (p.position[c.j].y - p.position[c.i].y);
    syy_all += term;
    if (dem::is_boundary(p.motion[c.i]) || dem::is_boundary(p.motion[c.j])) {
      syy_boundary += term;
      b.max_force = std::max(b.max_force, length(c.force));
    } else {
      interior.push_back(length(c.force));
    }
  }
  for (const dem::WallContact& c : w.wall_contacts()) {
    const double term = -c.force.y * (c.geom.point.y - p.position[c.i].y);
    syy_all += term;
    syy_boundary += term;
    b.max_force = std::max(b.max_force, length(c.force));
  }
  b.syy_share = syy_all != 0.0 ? syy_boundary / syy_all : 0.0;
  if (!interior.empty()) {
    const auto k = static_cast<std::size_t>(0.99 * static_cast<double>(interior.size() - 1));
    std::nth_element(interior.begin(), interior.begin() + static_cast<std::ptrdiff_t>(k), interior.end());
    b.interior_p99 = interior[k];
  }
  return b;
}

void add_sample_columns(const dem::World& w, const SampleOutline& o, const SampleReference* ref,
                        HistoryRow& row, MainStress main) {
  if (!(o.area > 0.0)) return;
  const Stress2 in = sample_stress(w, o).stress;
  const Stress2 b = boundary_stress(w, o);
  add_stress_columns(main == MainStress::kInternal ? in : b, row);
  row[Col::kSxxInternal] = in.xx;
  row[Col::kSyyInternal] = in.yy;
  row[Col::kSinPhiInternal] = stress_scalars(in).sin_phi;
  row[Col::kSxxBoundary] = b.xx;
  row[Col::kSyyBoundary] = b.yy;
  row[Col::kSinPhiBoundary] = stress_scalars(b).sin_phi;
  const BoundaryForces bf = boundary_forces(w);
  row[Col::kBoundarySyyShare] = bf.syy_share;
  row[Col::kBoundaryForceMax] = bf.max_force;
  row[Col::kInteriorForceP99] = bf.interior_p99;
  const double e = void_ratio(o.area, solids_area(w, o));
  row[Col::kVoidRatio] = e;
  row[Col::kSpecificVolume] = specific_volume(e);
  if (ref && ref->height > 0.0 && ref->width > 0.0 && ref->area > 0.0) {
    row[Col::kAxialStrain] = (ref->height - o.height) / ref->height;
    row[Col::kLateralStrain] = (ref->width - o.width) / ref->width;
    row[Col::kVolumetricStrain] = (o.area - ref->area) / ref->area;
  }
}

}  // namespace talus::analysis
