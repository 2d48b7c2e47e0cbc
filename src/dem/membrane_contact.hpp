#pragma once
// Contacts of a particle with the segments of a membrane (dem/membrane.hpp), with the contact laws of the
// walls (METHOD.md section 3).
//
// The overlap with segment k is the part of the particle behind the segment's line and within the
// segment's extent (geometry/segment_overlap.hpp: bounded by the bisectors at inner nodes), for a particle
// whose centroid is in front of the line; its normal is the segment's inward normal, and the relative
// velocity is the particle's against the segment's at the overlap's centroid. A particle pressed on a
// straight stretch of membrane overlaps several segments; so that it meets the same stiffness as on a wall of
// the same shape, whatever the number of segments it spans, the pieces share one contact line: each piece's
// length L_c is the sum of the chords of all the particle's pieces (the whole contact line along the
// membrane), so the `depth` law gives the piece F_n = k_n A_k / sum L, and the pieces together the wall's k_n
// A / L. The `area` law is additive already. The tangential spring and the viscous damping of a piece are
// scaled by its share A_k / A of the overlap for the same reason (the Coulomb cap follows F_n).
#include <span>
#include <vector>

#include "dem/contact.hpp"
#include "dem/membrane.hpp"
#include "dem/particles.hpp"
#include "dem/world.hpp"

namespace talus::dem {

// Appends particle i's membrane contacts to `out`, by segment (WallContact::wall = kMembraneWall + k,
// force = the force of the membrane on the particle), with the tangential history of `previous` (last
// step's wall contacts, sorted by (id, wall)). `frame` is the membrane's geometry of this step.
void membrane_contacts_of(const Particles& p, std::uint32_t i, const Membrane& m, const MembraneFrame& frame,
                          const ContactParams& cp, NormalLawFn law, double dt,
                          std::span<const WallContact> previous, std::vector<WallContact>& out);

}  // namespace talus::dem
