#pragma once
// The outline of a biaxial sample and the stresses measured on it (docs/method.md).
//
// A sample is bounded by four rigid walls (protocols::BoxWall order: left, right, bottom, top), by a ring
// of kinematic boundary particles (dem::Motion::kKinematic), or by a membrane between two platens
// (dem/membrane.hpp). The outline of a walled sample is the box; that of a ring is the convex hull of the
// ring particles' centroids, the area the reference names ("the area enclosed by the boundary particle
// centroids"); that of a membrane sample is the polygon of the membrane's nodes, closed by the platens.
// Pure measurement: no I/O, no control.
#include "analysis/measure.hpp"
#include "dem/world.hpp"
#include "geometry/polygon.hpp"

namespace talus::analysis {

struct SampleOutline {
  bool ring = false;      // false: the four walls of the world, or the membrane
  bool membrane = false;  // the membrane and its platens
  double width = 0;       // m: box width, the x extent of the ring centroids, or the membrane's mean
                          //   width area / height
  double height = 0;      // m: box height, the y extent of the ring centroids, or the platens' distance
  double area = 0;        // m^2: box area, the area of the hull of the ring centroids, or of the membrane
  Vec2 centre;            // m: box centre, the centre of the ring's extent, or the membrane's centroid
  Polygon hull;  // ring: the hull of the ring centroids; membrane: its nodes (counter-clockwise, not convex)
};

// The outline of a world's sample: its membrane if it has one, else its walls if it has four, else its
// ring of kinematic particles (empty, area 0, if it has none).
SampleOutline sample_outline(const dem::World& w);

// Solid area inside the outline, m^2: every particle for a walled or membrane sample; for a ring, the part
// of each particle inside the hull (exact convex clipping: the hull cuts the ring particles about in half).
double solids_area(const dem::World& w, const SampleOutline& o);

// The sample stress (Rothenburg, every particle-particle contact and every wall contact, compression
// positive) with the affine stiffness of the contact network
//   D_xx = kn / (A t) sum_c (n_x l_x)^2,  D_yy = kn / (A t) sum_c (n_y l_y)^2   (Pa per unit strain),
// the rate at which sigma_xx (sigma_yy) would grow if every contact followed a uniform strain eps_xx
// (eps_yy): a contact's overlap changes by -eps n_x l_x and its force by kn times that along n. The real
// assembly is softer (the particles rearrange), so a servo gain taken from D errs on the safe side.
struct SampleStress {
  Stress2 stress;
  double dxx = 0;
  double dyy = 0;
};
SampleStress sample_stress(const dem::World& w, const SampleOutline& o);

// The stress the boundary carries, (1 / (A t)) sum sym((x - centre) (x) f), compression positive, from the
// forces on the walls (platens and membrane segments included) at their contact points, or from the net
// contact force f on each ring particle at its centroid. In static equilibrium it equals sample_stress (every
// free particle's net force is zero); the difference measures how far from equilibrium the sample is.
Stress2 boundary_stress(const dem::World& w, const SampleOutline& o);

// The outline strains are measured from (the start of the shear stage).
struct SampleReference {
  double width = 0;   // m
  double height = 0;  // m
  double area = 0;    // m^2
};

// What the boundary carries that the interior does not (docs/method.md: a boundary must confine without
// forces of its own): the share of sigma_yy's Rothenburg sum that comes from contacts with the boundary
// (a wall, or a ring member), and the largest such contact force against the 99th percentile of the
// contact forces between free particles.
struct BoundaryForces {
  double syy_share = 0;     // of the Rothenburg sigma_yy
  double max_force = 0;     // N, largest contact force on the boundary
  double interior_p99 = 0;  // N
};
BoundaryForces boundary_forces(const dem::World& w);

// Which stress measure fills the main stress columns (sxx, syy, sxy, principal values, p, q, p2d, sin phi):
// the internal (Rothenburg) one or the boundary's. Both are also written to their own columns.
enum class MainStress { kInternal, kBoundary };

// Adds the columns of a sample outline: the main stress columns, the internal and the boundary stress
// (xx, yy, sin phi of each), void ratio and specific volume, and, with a reference, the axial, lateral and
// volumetric strains (shortening positive, dilation positive).
void add_sample_columns(const dem::World& w, const SampleOutline& o, const SampleReference* ref,
                        HistoryRow& row, MainStress main = MainStress::kInternal);

}  // namespace talus::analysis
