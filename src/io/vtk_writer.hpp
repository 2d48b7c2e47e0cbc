#pragma once
// VTK XML PolyData snapshots for ParaView (binary, appended, zlib-compressed: io/vtk_xml.hpp):
// particles_NNNNNN.vtp (polygons), contacts_NNNNNN.vtp (force chains: a line from centroid to centroid per
// contact, from centroid to contact point for a wall or membrane contact, and the membrane's segments;
// cell array wall_contact: 0, 1 and 2), series.pvd (every snapshot, its time value the snapshot's number
// NNNNNN, so the series is monotone across all stages), series_STAGE.pvd (the snapshots of the loading stage,
// e.g. series_shear.pvd, its time value the axial strain) and snapshots.csv (step, simulation time, stage and
// strain of each).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/particle_motion.hpp"
#include "core/fields.hpp"
#include "dem/world.hpp"

namespace talus::io {

// What a snapshot records beside the world.
struct SnapshotInfo {
  std::string stage;
  bool loading = false;     // of the loading stage (the shear stage of a biaxial test)
  double axial_strain = 0;  // of the loading stage, when `loading`
};

// One snapshot of a series, as snapshots.csv lists it and a checkpoint keeps it.
struct SnapshotRecord {
  std::int64_t step = 0;
  double time_s = 0;
  SnapshotInfo info;
};

template <MaybeConst<SnapshotInfo> S, class F>
void fields(S& s, F&& f) {
  f("stage", s.stage);
  f("loading", s.loading);
  f("axial_strain", s.axial_strain);
}
template <MaybeConst<SnapshotRecord> S, class F>
void fields(S& s, F&& f) {
  f("step", s.step);
  f("time_s", s.time_s);
  f("info", s.info);
}

class VtkSeries {
 public:
  explicit VtkSeries(std::filesystem::path dir);
  // Writes both snapshot files of the current state (`motion` per particle index; null: zero) and
  // rewrites the series files (atomically).
  void write(const dem::World& w, const SnapshotInfo& info, const analysis::ParticleMotion* motion);
  int count() const { return static_cast<int>(records_.size()); }
  // The snapshots written so far, and the series continued from them (resume).
  const std::vector<SnapshotRecord>& records() const { return records_; }
  void restore(const std::vector<SnapshotRecord>& records);

 private:
  void write_index() const;
  std::filesystem::path dir_;
  std::vector<SnapshotRecord> records_;
};

std::string particles_vtp(const dem::World& w, const SnapshotInfo& info,
                          const analysis::ParticleMotion* motion);
std::string contacts_vtp(const dem::World& w, const SnapshotInfo& info);
// File names of snapshot k.
std::string particles_file(std::size_t k);
std::string contacts_file(std::size_t k);

}  // namespace talus::io
