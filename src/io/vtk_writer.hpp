#pragma once
// VTK XML PolyData snapshots for ParaView: particles_NNNNNN.vtp (polygons), contacts_NNNNNN.vtp (force
// chains: a line from centroid to centroid per contact, from centroid to contact point for a wall or
// membrane contact, and the membrane's segments; cell array wall_contact: 0, 1 and 2) and series.pvd
// tying them to simulation time.
#include <filesystem>
#include <string>
#include <vector>

#include "dem/world.hpp"

namespace talus::io {

class VtkSeries {
 public:
  explicit VtkSeries(std::filesystem::path dir);
  // Writes both snapshot files of the current state and rewrites series.pvd (atomically).
  void write(const dem::World& w);
  int count() const { return static_cast<int>(entries_.size()); }
  // The times of the snapshots written so far, and the series continued from them (resume).
  std::vector<double> times() const;
  void restore(const std::vector<double>& times);

 private:
  struct Entry {
    double time;
    std::string particles;
    std::string contacts;
  };
  std::filesystem::path dir_;
  std::vector<Entry> entries_;
};

std::string particles_vtp(const dem::World& w);
std::string contacts_vtp(const dem::World& w);

}  // namespace talus::io
