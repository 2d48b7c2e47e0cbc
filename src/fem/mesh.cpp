// CGAL's constrained Delaunay mesher (Ruppert/Shewchuk refinement) on the body outline plus the weak-zone
// outlines. See docs/dependencies.md for why CGAL and docs/fem.md for the size criterion.
#include "fem/mesh.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

#include "core/assert.hpp"
#include "geometry/intersection.hpp"

namespace talus::fem {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<Kernel>;
using Fb = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag: overlapping weak zones may cross each other; CGAL then constructs the crossings.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
using Point = Cdt::Point;

// Shape bound of CGAL's criteria: B = 1 / (4 sin^2(theta_min)); 0.125 means theta_min ~ 20.7 degrees,
// the largest bound for which Ruppert refinement is guaranteed to terminate.
constexpr double kShapeBound = 0.125;

struct Outline {
  std::vector<Vec2> body;                       // body polyline including zone crossing points (ccw)
  std::vector<std::pair<Vec2, Vec2>> interior;  // zone edges that lie inside the body
};

// Position of p on the boundary of `body` as (edge, parameter), or edge -1 if p is not on it.
std::pair<int, double> on_boundary(std::span<const Vec2> body, Vec2 p, double tol) {
  const int n = static_cast<int>(body.size());
  for (int i = 0; i < n; ++i) {
    const Vec2 a = body[i];
    const Vec2 e = body[(i + 1) % n] - a;
    const double len2 = length_squared(e);
    const double t = std::clamp(dot(p - a, e) / len2, 0.0, 1.0);
    if (length(a + t * e - p) <= tol) return {i, t};
  }
  return {-1, 0.0};
}

Outline build_outline(const Polygon& body, const std::vector<WeakZone>& zones) {
  const Aabb box = bounding_box(body);
  const double tol = 1e-9 * std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
  std::vector<std::vector<std::pair<double, Vec2>>> on_edge(body.size());
  // Points already on the outline: the body's vertices, then the zones' crossings as they come. A zone
  // vertex within tol of one of them is that point, exactly: the clip reconstructs a body vertex inside a
  // zone from two edge lines, a few ulps off, and the refinement cannot split an outline edge of 1e-19 m
  // (CGAL's Refine_edges asserts; the release build would go on with a broken mesh).
  std::vector<Vec2> known(body.begin(), body.end());
  auto snap = [&](Vec2& p) {
    for (Vec2 q : known)
      if (length(p - q) <= tol) {
        p = q;
        return true;
      }
    return false;
  };
  Outline out;
  for (const WeakZone& z : zones) {
    if (check_convex(z.polygon) != PolygonIssue::kNone) throw std::invalid_argument("weak zone not convex");
    Polygon clipped;
    Overlap ov;
    if (!convex_overlap(make_ccw(z.polygon), body, ov, &clipped)) continue;
    const std::size_t m = clipped.size();
    std::vector<std::pair<int, double>> where(m);
    for (std::size_t k = 0; k < m; ++k) {
      const bool seen = snap(clipped[k]);
      where[k] = on_boundary(body, clipped[k], tol);
      if (where[k].first >= 0 && !seen) {
        on_edge[where[k].first].push_back({where[k].second, clipped[k]});
        known.push_back(clipped[k]);
      }
    }
    for (std::size_t k = 0; k < m; ++k) {
      const auto& wa = where[k];
      const auto& wb = where[(k + 1) % m];
      // An edge whose midpoint is on the body outline lies along it (the body is convex): already there.
      // (Both ends on the outline is not enough: a chord across the body has that too.)
      if (wa.first >= 0 && wb.first >= 0 &&
          on_boundary(body, 0.5 * (clipped[k] + clipped[(k + 1) % m]), tol).first >= 0)
        continue;
      out.interior.push_back({clipped[k], clipped[(k + 1) % m]});
    }
  }
  for (std::size_t i = 0; i < body.size(); ++i) {
    out.body.push_back(body[i]);
    auto& pts = on_edge[i];
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [t, p] : pts)
      if (t > 0.0 && t < 1.0) out.body.push_back(p);
  }
  return out;
}

void triangulate(const Outline& outline, double size, Cdt& cdt) {
  cdt.clear();
  const std::size_t n = outline.body.size();
  std::vector<Cdt::Vertex_handle> vh(n);
  for (std::size_t i = 0; i < n; ++i) vh[i] = cdt.insert(Point(outline.body[i].x, outline.body[i].y));
  for (std::size_t i = 0; i < n; ++i)
    if (vh[i] != vh[(i + 1) % n]) cdt.insert_constraint(vh[i], vh[(i + 1) % n]);
  for (const auto& [a, b] : outline.interior) {
    const auto va = cdt.insert(Point(a.x, a.y));
    const auto vb = cdt.insert(Point(b.x, b.y));
    if (va != vb) cdt.insert_constraint(va, vb);
  }
  CGAL::Delaunay_mesher_2<Cdt, Criteria> mesher(cdt);
  mesher.set_criteria(Criteria(kShapeBound, size));
  mesher.refine_mesh();
}

int count_in_domain(const Cdt& cdt) {
  int c = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain()) ++c;
  return c;
}

bool in_convex(const Polygon& ccw, Vec2 p) {
  for (std::size_t i = 0; i < ccw.size(); ++i)
    if (cross(ccw[(i + 1) % ccw.size()] - ccw[i], p - ccw[i]) < 0.0) return false;
  return true;
}

std::vector<int> boundary_loop(const Cdt& cdt, const std::map<Cdt::Vertex_handle, int>& index,
                               const std::vector<Vec2>& nodes, Vec2 start) {
  std::map<int, int> next;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    for (int i = 0; i < 3; ++i) {
      const auto nb = f->neighbor(i);
      if (!cdt.is_infinite(nb) && nb->is_in_domain()) continue;
      next[index.at(f->vertex(Cdt::ccw(i)))] = index.at(f->vertex(Cdt::cw(i)));
    }
  }
  // Start at the node closest to the body's first vertex so the loop does not depend on CGAL's order.
  int first = next.begin()->first;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& entry : next) {
    const double d = length_squared(nodes[entry.first] - start);
    if (d < best) best = d, first = entry.first;
  }
  std::vector<int> loop{first};
  for (int v = next.at(first); v != first; v = next.at(v)) {
    loop.push_back(v);
    if (loop.size() > next.size()) throw std::runtime_error("mesh boundary is not a single loop");
  }
  return loop;
}

Mesh extract(const Cdt& cdt, const Polygon& body, const std::vector<WeakZone>& zones) {
  Mesh mesh;
  std::map<Cdt::Vertex_handle, int> index;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<int, 3> tri{};
    for (int i = 0; i < 3; ++i) {
      const auto v = f->vertex(i);
      auto [it, fresh] = index.try_emplace(v, static_cast<int>(mesh.nodes.size()));
      if (fresh) mesh.nodes.push_back({v->point().x(), v->point().y()});
      tri[i] = it->second;
    }
    mesh.elements.push_back(tri);
  }
  std::vector<Polygon> ccw_zones;
  for (const WeakZone& z : zones) ccw_zones.push_back(make_ccw(z.polygon));
  for (const auto& t : mesh.elements) {
    const Vec2 c = (mesh.nodes[t[0]] + mesh.nodes[t[1]] + mesh.nodes[t[2]]) / 3.0;
    int zone = -1;
    for (std::size_t k = 0; k < zones.size(); ++k)
      if (in_convex(ccw_zones[k], c) && (zone < 0 || zones[k].strength_factor < zones[zone].strength_factor))
        zone = static_cast<int>(k);
    mesh.zone.push_back(zone);
  }
  mesh.boundary = boundary_loop(cdt, index, mesh.nodes, body[0]);
  return mesh;
}

double smallest_angle(const std::vector<Vec2>& nodes, const std::array<int, 3>& t) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Vec2 a = nodes[t[i]];
    const Vec2 u = nodes[t[(i + 1) % 3]] - a;
    const Vec2 v = nodes[t[(i + 2) % 3]] - a;
    const double c = cross(u, v);
    if (c <= 0.0) return -1.0;  // inverted or degenerate
    best = std::min(best, std::atan2(c, dot(u, v)));
  }
  return best;
}

// "Smart" Laplacian smoothing: each free node moves to the mean of its neighbours when that does not
// shrink the smallest angle of its elements. Ruppert refinement leaves sizes graded towards the outline;
// this evens them out, which lowers the CST's stress error (CGAL's own Lloyd optimiser iterates over an
// address-ordered set, so its result changes from run to run; this loop is deterministic). Nodes on the
// outline or on a weak-zone outline (elements of different zones around them) stay put.
void smooth(Mesh& mesh, int sweeps) {
  const int nn = static_cast<int>(mesh.nodes.size());
  std::vector<std::vector<int>> elems(nn);
  for (int e = 0; e < static_cast<int>(mesh.elements.size()); ++e)
    for (int i : mesh.elements[e]) elems[i].push_back(e);
  std::vector<char> fixed(nn, 0);
  for (int b : mesh.boundary) fixed[b] = 1;
  for (int i = 0; i < nn; ++i)
    for (int e : elems[i])
      if (mesh.zone[e] != mesh.zone[elems[i][0]]) fixed[i] = 1;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (int i = 0; i < nn; ++i) {
      if (fixed[i] || elems[i].empty()) continue;
      Vec2 sum{};
      int count = 0;
      double before = std::numeric_limits<double>::infinity();
      for (int e : elems[i]) {
        before = std::min(before, smallest_angle(mesh.nodes, mesh.elements[e]));
        for (int j : mesh.elements[e])
          if (j != i) sum += mesh.nodes[j], ++count;
      }
      const Vec2 old = mesh.nodes[i];
      mesh.nodes[i] = sum / count;  // each neighbour counted twice: still the plain mean
      double after = std::numeric_limits<double>::infinity();
      for (int e : elems[i]) after = std::min(after, smallest_angle(mesh.nodes, mesh.elements[e]));
      if (after < before) mesh.nodes[i] = old;
    }
  }
}

}  // namespace

Mesh mesh_convex_polygon(std::span<const Vec2> body_in, const MeshOptions& options) {
  if (check_convex(body_in) != PolygonIssue::kNone) throw std::invalid_argument("body polygon not convex");
  const Polygon body = make_ccw(Polygon(body_in.begin(), body_in.end()));
  const Outline outline = build_outline(body, options.zones);
  Cdt cdt;
  if (options.element_size > 0.0) {
    triangulate(outline, options.element_size, cdt);
    Mesh mesh = extract(cdt, body, options.zones);
    smooth(mesh, 5);
    return mesh;
  }
  const int target = std::max(options.target_elements, 2);
  // Edge length of an equilateral triangle of area A / N; CGAL's bound is a maximum edge length, so the
  // mean element comes out smaller and the first guess is enlarged. A few secant-like corrections on
  // size ~ 1 / sqrt(count) then bring the count within about 10 % of the target.
  const double equilateral = std::sqrt(4.0 * area(body) / (std::sqrt(3.0) * target));
  double size = 1.35 * equilateral;
  double best_size = size;
  double best_err = std::numeric_limits<double>::infinity();
  double last_size = 0.0;
  for (int iter = 0; iter < 6; ++iter) {
    triangulate(outline, size, cdt);
    last_size = size;
    const int count = count_in_domain(cdt);
    const double err = std::abs(count - target) / static_cast<double>(target);
    if (err < best_err) best_err = err, best_size = size;
    if (err < 0.08) break;
    size *= std::sqrt(static_cast<double>(count) / target);
  }
  if (best_size != last_size) triangulate(outline, best_size, cdt);
  Mesh mesh = extract(cdt, body, options.zones);
  smooth(mesh, 5);
  return mesh;
}

double min_angle(const Mesh& mesh) {
  double best = std::numbers::pi;
  for (const auto& t : mesh.elements) {
    for (int i = 0; i < 3; ++i) {
      const Vec2 a = mesh.nodes[t[i]];
      const Vec2 u = mesh.nodes[t[(i + 1) % 3]] - a;
      const Vec2 v = mesh.nodes[t[(i + 2) % 3]] - a;
      best = std::min(best, std::atan2(std::abs(cross(u, v)), dot(u, v)));
    }
  }
  return best;
}

std::vector<MeshEdge> mesh_edges(const Mesh& mesh) {
  // Half-edges as (smaller node, larger node, element), sorted: an edge's elements are adjacent, in
  // ascending element order.
  std::vector<std::array<int, 3>> half;
  half.reserve(3 * mesh.elements.size());
  for (std::size_t e = 0; e < mesh.elements.size(); ++e)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.elements[e][k], b = mesh.elements[e][(k + 1) % 3];
      half.push_back({std::min(a, b), std::max(a, b), static_cast<int>(e)});
    }
  std::sort(half.begin(), half.end());
  std::vector<MeshEdge> edges;
  edges.reserve(half.size() / 2 + 1);
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j][0] == half[i][0] && half[j][1] == half[i][1]) ++j;
    TALUS_ASSERT(j - i <= 2);  // a valid triangulation: at most two triangles per edge
    edges.push_back({half[i][0], half[i][1], half[i][2], j - i > 1 ? half[i + 1][2] : -1});
    i = j;
  }
  return edges;
}

}  // namespace talus::fem
