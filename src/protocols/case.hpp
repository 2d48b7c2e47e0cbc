#pragma once
// The plain description of one case, filled by the io layer from a case config file.
#include <array>
#include <cstdint>
#include <string>

#include "coupling/config.hpp"
#include "dem/generation.hpp"
#include "dem/params.hpp"

namespace talus::protocols {

enum class TestKind { kDeposition, kCompression, kBiaxial };

// Boundary of a biaxial sample (docs/method.md): a ring of kinematic particles (the reference), four
// rigid walls, or a flexible membrane between two rigid platens (protocols/membrane_boundary.hpp).
enum class Boundary { kParticles, kWalls, kMembrane };

// The stress the biaxial servo holds at the confining pressure: the sample's internal (Rothenburg) stress,
// as the reference does ("the average amount of internal stresses of particles reaches the pre-defined
// confining pressure"), or the stress the boundary carries.
enum class ServoStress { kInternal, kBoundary };

struct TestParams {
  TestKind kind = TestKind::kDeposition;
  // deposition: run until the kinetic energy has fallen by settle_ratio from its peak (after at least
  // min_steps), or max_steps.
  std::int64_t max_steps = 200000;
  std::int64_t min_steps = 1000;
  double settle_ratio = 1e-6;
  // compression: the top wall moves down at strain_rate (1/s) times the initial height until
  // axial_strain_max; the other walls are fixed.
  double strain_rate = 0.05;
  double axial_strain_max = 0.05;
  // compression: if > 0, the sample is first compacted isotropically to this wall stress (Pa) by the
  // box walls (stage "compaction", without breakage), with contact friction `compaction_friction`
  // (a lower friction gives a denser sample); strains are then measured from the compacted state.
  double confining_pressure = 0.0;
  double compaction_friction = -1.0;  // < 0: the material's friction

  // biaxial (docs/method.md): compaction by the four walls to compaction_stress (<= 0: the
  // confining pressure), relaxation, isotropic confining by the servo, shear at axial strain_rate (or the
  // rate of the target inertial_number when strain_rate <= 0) to axial_strain_max with the lateral stress
  // held at confining_pressure.
  Boundary boundary = Boundary::kParticles;
  double inertial_number = 7.5e-4;
  double compaction_stress = 0.0;  // Pa
  double compaction_rate = 5.0;    // 1/s: wall speed over the box size while the walls close in
  double servo_gain = 0.3;         // fraction of the stress gap closed per step on the boundary stiffness
  double servo_integral = 0.1;     // fraction of the proportional rate the servo learns per step
  double servo_max_rate = 0.0;     // 1/s: cap on the servo's boundary strain rate (0: 10 x shear rate)
  ServoStress servo_stress = ServoStress::kInternal;
  // The tether of the ring's side members, as a multiple of sigma_3 t (N/m): a member pushed along its side
  // by a typical contact force sigma_3 d t moves d / ring_tether from its anchor.
  double ring_tether = 20.0;
  double servo_tolerance = 0.01;          // relative: confining is reached when both stresses are this close
  double max_unbalanced = 0.01;           // relaxation and confining end below this unbalanced force ratio
  std::int64_t hold_steps = 500;          // confining: steps the target must hold before shear starts
  std::int64_t stage_max_steps = 200000;  // relaxation and confining: give up waiting after this
  // Friction of the walls (compaction, relaxation, and the whole test with boundary = walls): 0, the
  // lubricated platens of a laboratory biaxial test, so the lateral wall stress is the sample's sigma_3;
  // < 0 the material friction.
  double wall_friction = 0.0;
  // boundary = membrane: the membrane's axial stiffness E_m t_m (sheet modulus x sheet thickness, N/m) over
  // confining_pressure x the sample height at the start of confining. Its hoop stress T / R is then at
  // most 2 x this x its strain x the confining pressure (R >= H / 2); docs/method.md.
  double membrane_stiffness = 0.01;
};

// Steps between checkpoints by default: a run the health check stops keeps a state at most this many
// steps old to resume from (a 200-particle checkpoint is about 140 kB, written in milliseconds; the
// reference's 500-particle sample takes about 65,000 steps).
inline constexpr std::int64_t kDefaultCheckpointEvery = 10000;

struct OutputParams {
  std::int64_t every = 1000;    // steps between history rows
  double every_strain = 0.001;  // loading stage: also a row at every such increment of axial strain
  std::int64_t vtk_every = 0;   // steps between VTK snapshots (0: first and last only)
  std::int64_t checkpoint_every = kDefaultCheckpointEvery;  // steps between checkpoints (0: none)
};

struct Case {
  std::string name;
  dem::GenerationParams sample;
  dem::DemParams dem;
  TestParams test;
  OutputParams output;
  coupling::BreakageConfig breakage;  // breakage inside the DEM (docs/fem.md)
  int threads = 1;
};

}  // namespace talus::protocols
