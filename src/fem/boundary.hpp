#pragma once
// The boundary of a body's mesh, parametrised by arc length s in [0, perimeter), counter-clockwise from
// boundary node 0, and the patches that spread a contact's load over it (docs/fem.md: a uniform
// traction over the contact zone, as consistent nodal forces).
#include <span>
#include <vector>

#include "core/vec2.hpp"
#include "fem/load_case.hpp"
#include "fem/mesh.hpp"

namespace talus::fem {

// std::fmod(s, p) for p > 0, bit for bit, without the library call in the cases an arc position meets:
// s in [0, p) is itself; s in [p, 2p) gives s - p, which is exact (Sterbenz) as fmod's result is; s in
// (-p, 0) keeps its sign and value, as fmod does. Anything else (and NaN) goes to std::fmod.
inline double fmod_positive(double s, double p);

class Boundary {
 public:
  // One vertex of the body (counter-clockwise) and the straight run of boundary edges to the next: the
  // arc position of a point of the outline is that of its run's corner plus its distance along the run.
  struct Corner {
    Vec2 at;
    Vec2 edge;           // to the next corner
    double length2 = 0;  // its squared length
    double arc = 0;      // arc length of the corner
    double run = 0;      // arc length from it to the next corner
  };

  Boundary() = default;
  // The boundary loop of `mesh`, whose outline is the convex `polygon` (either orientation). Throws
  // std::runtime_error if a corner of the polygon is not a boundary node.
  Boundary(const Mesh& mesh, std::span<const Vec2> polygon);

  int n() const { return static_cast<int>(xy_.size()); }  // boundary nodes n_b
  double perimeter() const { return arc_.back(); }
  std::span<const double> arc_lengths() const {
    return arc_;
  }                                                    // at boundary node k (n_b + 1: last = perimeter)
  std::span<const Vec2> nodes() const { return xy_; }  // boundary node k's position
  std::span<const Corner> corners() const { return corners_; }
  // An upper bound on |x| + |y| of every corner, plus the perimeter, m: the length scale of the boundary
  // data's rounding.
  double coordinate_scale() const { return coordinate_scale_; }

  // Arc length of the boundary point nearest to p (the first of equally near runs).
  double arc_position(Vec2 p) const;
  Vec2 point(double s) const;
  Vec2 tangent(double s) const;  // unit, counter-clockwise
  // The boundary edge (from boundary node k to k + 1) that holds arc position s (any real s, taken modulo
  // the perimeter): the last k with arc_lengths()[k] <= s.
  int edge_at(double s) const;

  // Adds to `lc` a patch spreading a unit force uniformly over the arc [s0, s1] (s0 <= s1 <= s0 +
  // perimeter; wraps around). A zero-length arc is a point force at s0 shared by its edge's two nodes.
  // Returns the patch index.
  int add_arc_patch(LoadCase& lc, double s0, double s1) const;
  // The weights that add_arc_patch(lc, s0, s1) gives its entries, in their order: visit(bnode, weight)
  // for each (the same arithmetic, so sums over them equal sums over the entries bit for bit).
  template <class Visit>
  void for_each_arc_weight(double s0, double s1, Visit&& visit) const;
  // A patch on one boundary node.
  int add_node_patch(LoadCase& lc, int bnode) const;

  // The squared distance from p to a corner's run, and the arc position s of the run's nearest point: the
  // one expression every search for the nearest boundary point uses, so that they agree bit for bit.
  static double run_distance2(const Corner& c, Vec2 p, double& s);

 private:
  int edge_search(double s) const;  // edge_at outside its window

  std::vector<double> arc_;        // arc length at boundary node k (size n_b + 1; last = perimeter)
  std::vector<Vec2> xy_;           // boundary node k's position
  std::vector<Corner> corners_;    // one array, so that a check whose model is in main memory waits for
                                   // few cache lines
  double nodes_per_length_ = 0.0;  // n_b / perimeter, 1/m: edge_at's first guess
  double coordinate_scale_ = 0.0;
};

}  // namespace talus::fem

// The inline definitions of the hot paths (edge_at, for_each_arc_weight, run_distance2).
#include "fem/boundary_inline.hpp"
