#pragma once
// Plain parameters of the DEM engine (SI). Filled by the io layer from the case config.
#include "core/vec2.hpp"

namespace talus::dem {

enum class NormalLaw { kDepth, kArea };

struct ContactParams {
  NormalLaw normal_law = NormalLaw::kDepth;
  double kn = 2e7;             // normal stiffness, N/m (reference value)
  double ks = 2e7;             // tangential stiffness, N/m
  double friction = 0.5;       // Coulomb coefficient mu
  double area_ref_length = 0;  // l_ref of the `area` law, m (0: mean particle size at set-up)
  double viscous_damping = 0;  // normal contact damping ratio beta (0: none); c_n = 2 beta sqrt(m_eff kn)
  double wall_friction = -1;   // Coulomb coefficient of particle-wall contacts (< 0: `friction`)
};

// What Cundall's local damping measures a free particle's velocity against: rest (the classical form), or
// the world's boundary field v = diag(exx, eyy) (x - centre), the affine deformation the boundary imposes,
// so that the damping resists the particles' fluctuations about the imposed deformation and not the
// deformation itself (docs/method.md).
enum class DampingFrame { kRest, kBoundaryField };

struct DemParams {
  ContactParams contact;
  double density = 2500.0;     // kg/m^3
  double thickness = 0.01;     // out-of-plane thickness t, m
  double local_damping = 0.0;  // Cundall non-viscous damping coefficient alpha in [0, 1)
  DampingFrame damping_frame = DampingFrame::kRest;
  double dt_safety = 0.1;  // c in dt = c * 2 sqrt(m_min / kn)
  double target_dt = 0;    // mass scaling: if > 0, light particles get mass raised so dt >= target_dt
  Vec2 gravity{};          // m/s^2
};

}  // namespace talus::dem
