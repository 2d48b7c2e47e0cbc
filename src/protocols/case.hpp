#pragma once
// The plain description of one case, filled by the io layer from a case config file.
#include <cstdint>
#include <string>

#include "dem/generation.hpp"
#include "dem/params.hpp"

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
};

struct OutputParams {
  std::int64_t every = 1000;   // steps between history rows
  std::int64_t vtk_every = 0;  // steps between VTK snapshots (0: first and last only)
};

struct Case {
  std::string name;
  dem::GenerationParams sample;
  dem::DemParams dem;
  TestParams test;
  OutputParams output;
  int threads = 1;
};

}  // namespace talus::protocols
