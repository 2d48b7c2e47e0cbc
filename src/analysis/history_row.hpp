#pragma once
// One row of history.csv (INTERFACE.md): every column, empty where a protocol has no value for it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace talus::analysis {

enum class Col : int {
  kStep,
  kTime,
  kAxialStrain,
  kLateralStrain,
  kVolumetricStrain,
  kSxx,
  kSyy,
  kSxy,
  kSigma1,
  kSigma3,
  kP,
  kQ,
  kP2d,
  kSinPhi,
  kVoidRatio,
  kSpecificVolume,
  kNParticles,
  kNBrokenOriginal,
  kBreakagePercent,
  kNBreakEvents,
  kMarsalBg,
  kCoordination,
  kKineticEnergy,
  kMaxOverlapRatio,
  kInertialNumber,
  kDt,
  kSxxBoundary,
  kSyyBoundary,
  kHardinBr,
  kEinavBr,
  kSxxInternal,
  kSyyInternal,
  kSinPhiInternal,
  kSinPhiBoundary,
  kBoundarySyyShare,
  kBoundaryForceMax,
  kInteriorForceP99,
  kCount
};

// Column names in file order; "stage" is written after time_s.
inline constexpr std::array<std::string_view, static_cast<int>(Col::kCount)> kColumnNames = {
    "step", "time_s", "axial_strain", "lateral_strain", "volumetric_strain", "sxx_pa", "syy_pa", "sxy_pa",
    "sigma1_pa", "sigma3_pa", "p_pa", "q_pa", "p2d_pa", "sin_phi", "void_ratio", "specific_volume",
    "n_particles", "n_broken_original", "breakage_percent", "n_break_events", "marsal_bg",
    "coordination_number", "kinetic_energy_j", "max_overlap_ratio", "inertial_number", "dt_s",
    // Extensions of INTERFACE.md: the boundary's stress (the cross-check of the Rothenburg tensor), the
    // relative breakage factors of Hardin and Einav, and both stress measures side by side (the main
    // stress columns are the one the biaxial servo holds).
    "sxx_boundary_pa", "syy_boundary_pa", "hardin_br", "einav_br", "sxx_internal_pa", "syy_internal_pa",
    "sin_phi_internal", "sin_phi_boundary", "boundary_syy_share", "boundary_force_max_n",
    "interior_force_p99_n"};

struct HistoryRow {
  std::string stage;
  std::array<std::optional<double>, static_cast<int>(Col::kCount)> v{};
  std::optional<double>& operator[](Col c) { return v[static_cast<int>(c)]; }
  const std::optional<double>& operator[](Col c) const { return v[static_cast<int>(c)]; }
};

}  // namespace talus::analysis
