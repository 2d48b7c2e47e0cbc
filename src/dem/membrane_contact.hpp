#pragma once
// Contacts of a particle with the segments of a membrane (dem/membrane.hpp).
//
// The overlap with segment k is the part of the particle behind the segment's line and within the
// segment's extent (geometry/segment_overlap.hpp: bounded by the bisectors at inner nodes), for a particle
// whose centroid is in front of the line. The membrane is an elastic foundation to the particle, of
// stiffness k_n / l per unit length (l the particle's mean face length, perimeter / vertex count): the
// energy (k_n / 2 l) of the integral of depth^2 along the segments, whose derivatives are, for each piece,
// a force k_n A_k / l (A_k its area) along the segment's inward normal through the piece's centroid, on the
// particle, and shared by the segment's nodes by the lever rule. A face of mean length pressed by delta
// feels the wall's k_n delta; a longer contact (a particle the membrane wraps) proportionally more, a vertex
// less (k_n delta^2 (tan a + tan b) / (2 l) for half-angles a, b: a soft sleeve yields to corners).
// It is not the walls' law: theirs (k_n A / L, or k_n A / l_ref) spread over the pieces gives forces that
// depend on the particle's whole chord L, which jumps as a node crosses a face's edge or a face tilts
// against a segment; not derived from an energy, they feed the membrane's soft modes (nodes sliding along
// faces, the membrane swaying into voids) faster than local damping drains them. The foundation's forces
// derive from its energy (tests/dem/test_membrane.cpp). The tangential spring and the viscous damping of
// a piece are scaled by its share A_k / A of the contact (the Coulomb cap follows its normal force). The
// contact's line (WallContact::geom.length, for reports) is the sum of the pieces' chords, its depth the
// overlap's area over that line.
#include <span>
#include <vector>

#include "dem/contact.hpp"
#include "dem/membrane.hpp"
#include "dem/particles.hpp"
#include "dem/world.hpp"

namespace talus::dem {

// Appends particle i's membrane contacts to `out` (kinematic particles included: they are moving rigid
// bodies to it; a sample never has both a ring and a membrane), by segment (WallContact::wall = kMembraneWall
// + k, force = the force of the membrane on the particle), with the tangential history of `previous` (last
// step's wall contacts, sorted by (id, wall)). `frame` is the membrane's geometry of this step.
void membrane_contacts_of(const Particles& p, std::uint32_t i, const Membrane& m, const MembraneFrame& frame,
                          const ContactParams& cp, double dt, std::span<const WallContact> previous,
                          std::vector<WallContact>& out);

}  // namespace talus::dem
