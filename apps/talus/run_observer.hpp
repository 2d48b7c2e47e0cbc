#pragma once
// The observer of a case run: history rows, VTK snapshots and progress lines.
#include <chrono>
#include <filesystem>
#include <optional>

#include "io/history_writer.hpp"
#include "io/vtk_writer.hpp"
#include "protocols/case.hpp"
#include "protocols/run.hpp"

namespace talus::app {

class CaseObserver : public protocols::Observer {
 public:
  CaseObserver(const protocols::Case& c, const std::filesystem::path& out, bool quiet);
  void on_step(const dem::World& w, std::string_view stage) override;
  void on_breaks(const dem::World& w, const std::vector<protocols::BreakEvent>& events) override;
  std::int64_t n_break_events() const { return n_events_; }
  bool stop_requested() override;
  // Writes the final history row and snapshot and commits history.csv.
  void finish(const dem::World& w, std::string_view stage);

 private:
  void row(const dem::World& w, std::string_view stage);
  void progress(const dem::World& w, std::string_view stage, bool force);

  const protocols::Case& case_;
  io::HistoryWriter history_;
  io::AtomicStream breaks_;
  io::VtkSeries vtk_;
  bool quiet_;
  bool tty_;
  std::string stage_;
  double w0_ = 0;
  double h0_ = 0;
  std::int64_t last_row_ = -1;
  std::int64_t n_events_ = 0;
  std::int64_t last_vtk_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_progress_;
};

}  // namespace talus::app
