#pragma once
// The membrane boundary of the biaxial test (test.boundary = "membrane", docs/method.md). The sample
// is compacted and relaxed in the box of four walls; at the start of confining the side walls give way to
// a flexible membrane (dem/membrane.hpp) laid along the sample's sides where they stood. The membrane
// carries the confining pressure (constant); the platens (the bottom and top walls) are servo-controlled
// to it while confining and move at the axial rate in shear.
#include "analysis/sample.hpp"
#include "dem/world.hpp"
#include "protocols/biaxial.hpp"
#include "protocols/case.hpp"

namespace talus::protocols {

// Segment length over the smallest particle's size (min Feret width): short enough that the membrane
// wraps the particles (the smallest spans two segments), long enough to keep the node count, and the
// cost, low.
inline constexpr double kMembraneSegmentRatio = 0.5;

// Replaces the side walls of a box sample (protocols/box.hpp order) by a membrane at their positions, the
// confining pressure on it, from the bottom platen to the top one; the platens become walls 0 and 1.
// Node mass: the lightest particle's (as integrated, mass scaling included), so the nodes keep the time
// step (docs/method.md).
void switch_to_membrane(dem::World& w, const TestParams& t);

// What the servo reads from a membrane sample: axially the boundary stress (analysis::boundary_stress: the
// platens' and the membrane's contact forces) and the platens' immediate stiffness, as for walls,
//   K_yy = kn (n_bottom + n_top) (H / 2) / (2 W t),  W the mean width;
// laterally, where the membrane holds the confining pressure itself (K_xx = 0, no servo, and no target
// for the confining stage to reach), the internal (Rothenburg) stress: the membrane's own contact forces
// carry its nodes' vibration (each as heavy as the lightest particle) and scatter more from step to step.
BoundaryLoad membrane_boundary_load(const dem::World& w, const analysis::SampleOutline& o);

// Moves each platen at half the axial boundary rate eyy (1/s, negative shortens) times the height, and
// keeps their loaded lengths at the sample's width along them.
void drive_platens(dem::World& w, double eyy, double height);

}  // namespace talus::protocols
