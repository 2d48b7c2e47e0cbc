#pragma once
// Each particle's motion since the start of the loading stage (the shear stage of a biaxial test): its
// centroid displacement and its rotation, the fields that show shear bands. The reference is taken once,
// at the start of the stage, keyed by particle id. A fragment born later inherits its parent's reference
// shifted by its own offset from the parent's centroid at the split, and the parent's rotation so far,
// so that both fields are continuous through a split: at birth a fragment has its parent's displacement
// and rotation.
#include <cstdint>
#include <vector>
#include "core/fields.hpp"

#include "core/vec2.hpp"
#include "dem/particles.hpp"

namespace talus::analysis {

// Sorted by id (fragments get ids above every existing one, so births append in order).
struct MotionReference {
  std::vector<std::int64_t> id;
  std::vector<Vec2> centroid;  // m: where the displacement is measured from
  std::vector<double> angle;   // rad: what the rotation is measured from
};
template <MaybeConst<MotionReference> S, class F>
void fields(S& s, F&& f) {
  f("id", s.id);
  f("centroid", s.centroid);
  f("angle", s.angle);
}

// Per particle index of the Particles it was computed for.
struct ParticleMotion {
  std::vector<Vec2> displacement;  // m
  std::vector<double> rotation;    // rad, counter-clockwise positive
};

// The reference of every particle as it is now.
MotionReference motion_reference(const dem::Particles& p);

// The references of the two fragments of a split: `parent` broke at angle `parent_angle` (rad) into
// `child_a` and `child_b`, which are in `p`. The parent's centroid at the split is the area-weighted
// centroid of the two fragments (their union is the parent). A parent without a reference (broken before
// the stage) gives its fragments none. The parent's entry is dropped.
void inherit_reference(MotionReference& r, const dem::Particles& p, std::int64_t parent, double parent_angle,
                       std::int64_t child_a, std::int64_t child_b);

// Displacement and rotation of every particle of `p` since its reference; zero for a particle without one.
ParticleMotion motion_since(const MotionReference& r, const dem::Particles& p);

}  // namespace talus::analysis
