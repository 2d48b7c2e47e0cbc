#pragma once
// Quality triangulation of a convex body into 3-node triangles (the CST mesh of docs/fem.md).
// Weak zones are inserted as constraints so that their outlines are element edges, and every element
// records the zone it belongs to. Lengths in m.
#include <array>
#include <span>
#include <vector>

#include "core/vec2.hpp"
#include "geometry/polygon.hpp"

namespace talus::fem {

// An element set with its own rock strength: every element whose centroid lies in `polygon` (convex) has
// its uniaxial compressive strength multiplied by `strength_factor` (0 < factor).
struct WeakZone {
  Polygon polygon;
  double strength_factor = 1.0;
};

struct MeshOptions {
  int target_elements = 200;  // aimed-for element count (within about 15 %)
  double element_size = 0.0;  // m; when > 0 it replaces target_elements as the edge-length bound
  std::vector<WeakZone> zones;
};

struct Mesh {
  std::vector<Vec2> nodes;                   // m
  std::vector<std::array<int, 3>> elements;  // counter-clockwise node indices
  std::vector<int> zone;                     // per element: index into MeshOptions::zones, or -1
  std::vector<int> boundary;                 // boundary node indices, counter-clockwise loop
};

// Meshes a convex polygon (either orientation). Deterministic: the same input gives the same mesh.
// Throws std::invalid_argument if the polygon is not a valid convex polygon or a zone is not convex.
Mesh mesh_convex_polygon(std::span<const Vec2> body, const MeshOptions& options);

// Element quality: smallest interior angle (rad) of every element.
double min_angle(const Mesh& mesh);

// An edge of the mesh, a < b, with its one or two elements (e0 < e1; e1 = -1 on the boundary).
struct MeshEdge {
  int a = 0, b = 0;
  int e0 = -1, e1 = -1;
};

// Every edge once, sorted by (a, b): a deterministic order (ES-FEM's smoothing domains and the
// edge-mean stress recovery).
std::vector<MeshEdge> mesh_edges(const Mesh& mesh);

}  // namespace talus::fem
