#pragma once
// The plain description of one case, filled by the io layer from a case config file.
#include <cstdint>
#include <string>

#include "breakage/analyse.hpp"
#include "dem/generation.hpp"
#include "dem/params.hpp"
#include "fem/body_model.hpp"

namespace talus::protocols {

enum class TestKind { kDeposition, kCompression };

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
};

struct OutputParams {
  std::int64_t every = 1000;   // steps between history rows
  std::int64_t vtk_every = 0;  // steps between VTK snapshots (0: first and last only)
};

// Breakage inside the DEM (METHOD.md sections 5-9).
struct BreakageConfig {
  bool enabled = false;
  breakage::BreakageParams params;    // rock strength, support mode, criterion and thresholds
  fem::BodyModelOptions model;        // elements per particle, plane strain/stress, E, nu
  std::int64_t check_every = 1;       // steps between checks (the reference checks every step)
  double min_fragment_size = 0.0005;  // comminution limit: smallest min Feret width of a fragment, m
  int max_vertices = 24;              // a fragment with more vertices vetoes the split
  int min_contacts = 2;               // particles with fewer contacts are not analysed
};

struct Case {
  std::string name;
  dem::GenerationParams sample;
  dem::DemParams dem;
  TestParams test;
  OutputParams output;
  BreakageConfig breakage;
  int threads = 1;
};

}  // namespace talus::protocols
