#pragma once
// The observer of a case run: history rows, breaks.csv, grading curves, VTK snapshots, progress lines,
// and the peak figures summary.json reports.
#include <filesystem>
#include <optional>

#include "analysis/breakage_factors.hpp"
#include "analysis/particle_motion.hpp"
#include "analysis/sample.hpp"
#include "core/fields.hpp"
#include "io/history_writer.hpp"
#include "io/vtk_writer.hpp"
#include "progress_meter.hpp"
#include "protocols/case.hpp"
#include "protocols/run.hpp"
#include "run_hooks.hpp"

namespace talus::app {

// The figures of the shear (or loading) stage that summary.json reports, from the history rows.
struct PeakFigures {
  double sin_phi_max = -1;  // < 0: no loading stage row yet
  double axial_strain_at_phi_max = 0;
  double q_max = 0;
  double breakage_percent = 0;  // of the last row
  double marsal_bg = 0;
  double inertial_number = -1;
  double axial_rate = 0;
  double sin_phi_max_internal = -1;  // the peaks of the two stress measures (the main one is sin_phi_max)
  double sin_phi_max_boundary = -1;
  double void_ratio_start = -1;  // at the first row of the loading stage (< 0: none yet)
  double specific_volume_start = -1;
  double breakage_percent_start = 0;  // there: breakage in the stages before (breakage.stages), %
  double marsal_bg_start = 0;
};

// How quasi-static the shear stage is (docs/method.md), from its history rows: the effective inertial
// number of every row, and past 1 % axial strain the gaps of the internal lateral stress from the target
// (the confining pressure) and from the boundary's lateral stress, each relative to the target.
struct QuasiStaticRecord {
  std::vector<double> target_gaps;    // (sxx_internal - sigma_c) / sigma_c
  std::vector<double> boundary_gaps;  // (sxx_internal - sxx_boundary) / sigma_c
  double inertial_number_max = 0;
  double inertial_number_sum = 0;
  std::int64_t rows = 0;
};

// Every field once, with its name, in the order checkpoints store them (io/binary.hpp).
template <MaybeConst<PeakFigures> S, class F>
void fields(S& s, F&& f) {
  f("sin_phi_max", s.sin_phi_max);
  f("axial_strain_at_phi_max", s.axial_strain_at_phi_max);
  f("q_max", s.q_max);
  f("breakage_percent", s.breakage_percent);
  f("marsal_bg", s.marsal_bg);
  f("inertial_number", s.inertial_number);
  f("axial_rate", s.axial_rate);
  f("sin_phi_max_internal", s.sin_phi_max_internal);
  f("sin_phi_max_boundary", s.sin_phi_max_boundary);
  f("void_ratio_start", s.void_ratio_start);
  f("specific_volume_start", s.specific_volume_start);
  f("breakage_percent_start", s.breakage_percent_start);
  f("marsal_bg_start", s.marsal_bg_start);
}

template <MaybeConst<QuasiStaticRecord> S, class F>
void fields(S& s, F&& f) {
  f("target_gaps", s.target_gaps);
  f("boundary_gaps", s.boundary_gaps);
  f("inertial_number_max", s.inertial_number_max);
  f("inertial_number_sum", s.inertial_number_sum);
  f("rows", s.rows);
}

// What a checkpoint keeps of the observer, so that a resumed run writes the same files.
struct ObserverState {
  std::uint64_t history_bytes = 0;  // lengths of the unfinished history.csv and breaks.csv
  std::uint64_t breaks_bytes = 0;
  std::vector<io::SnapshotRecord> snapshots;
  std::string stage;
  double axial_rate = 0;
  double inertial_number = -1;
  bool has_reference = false;
  analysis::SampleReference reference;
  std::vector<double> sieves_m;
  analysis::GradingCurve initial_grading;
  PeakFigures peak;
  QuasiStaticRecord quasi_static;
  double strain = 0;
  std::int64_t last_row = -1;
  std::int64_t n_events = 0;
  std::vector<std::int64_t> fragment_lifetimes;
  std::int64_t last_vtk = -1;
  double solid_area_initial = 0;
  double wall_time_s = 0;             // of the run before it was interrupted
  bool has_motion_reference = false;  // the particles' reference of the loading stage (snapshot fields)
  analysis::MotionReference motion_reference;
};

// Every field once, with its name, in the order checkpoints store them (io/binary.hpp).
template <MaybeConst<ObserverState> S, class F>
void fields(S& s, F&& f) {
  f("history_bytes", s.history_bytes);
  f("breaks_bytes", s.breaks_bytes);
  f("snapshots", s.snapshots);
  f("stage", s.stage);
  f("axial_rate", s.axial_rate);
  f("inertial_number", s.inertial_number);
  f("has_reference", s.has_reference);
  f("reference", s.reference);
  f("sieves_m", s.sieves_m);
  f("initial_grading", s.initial_grading);
  f("peak", s.peak);
  f("quasi_static", s.quasi_static);
  f("strain", s.strain);
  f("last_row", s.last_row);
  f("n_events", s.n_events);
  f("fragment_lifetimes", s.fragment_lifetimes);
  f("last_vtk", s.last_vtk);
  f("solid_area_initial", s.solid_area_initial);
  f("wall_time_s", s.wall_time_s);
  f("has_motion_reference", s.has_motion_reference);
  f("motion_reference", s.motion_reference);
}
std::string encode_observer_state(const ObserverState& s);
ObserverState decode_observer_state(const std::string& bytes);

class CaseObserver : public protocols::Observer {
 public:
  // A new run, or (with `resume`) the continuation of the run whose checkpoint held `resume`.
  // `hooks` say how progress is reported and when to stop (run_hooks.hpp).
  CaseObserver(const protocols::Case& c, const std::filesystem::path& out, const RunHooks& hooks,
               const ObserverState* resume = nullptr);
  void on_checkpoint(const dem::World& w, const protocols::ProtocolState& st) override;
  void on_step(const dem::World& w, const protocols::StepInfo& info) override;
  void on_breaks(const dem::World& w, const std::vector<protocols::BreakEvent>& events) override;
  std::int64_t n_break_events() const { return n_events_; }
  // Steps from birth to break of every fragment that broke again, in the order of the events.
  const std::vector<std::int64_t>& fragment_lifetimes() const { return fragment_lifetimes_; }
  bool stop_requested() override;
  // Writes the final history row, snapshot and grading curve and commits history.csv and breaks.csv.
  void finish(const dem::World& w);
  const PeakFigures& peak() const { return peak_; }
  const QuasiStaticRecord& quasi_static() const { return quasi_static_; }
  double solid_area_initial() const { return solid_area_initial_; }
  // The stage of the last step.
  const std::string& stage() const { return stage_; }
  // Wall-clock seconds of this run, including the part before an interruption it resumed.
  double wall_time_s() const;

 private:
  void row(const dem::World& w, const protocols::StepInfo& info);
  void add_grading_columns(const dem::World& w, analysis::HistoryRow& r);
  void write_peak_snapshot(const dem::World& w, double sin_phi);
  void write_snapshot(const dem::World& w);
  io::SnapshotInfo snapshot_info(const dem::World& w) const;
  analysis::ParticleMotion motion_now(const dem::World& w) const;
  void record_loading_row(const dem::World& w, const protocols::StepInfo& info, analysis::HistoryRow& r);

  const protocols::Case& case_;
  std::filesystem::path out_;
  io::HistoryWriter history_;
  io::AtomicStream breaks_;
  io::VtkSeries vtk_;
  std::string stage_;
  std::string last_stage_;  // the text last_info_.stage points into
  protocols::StepInfo last_info_;
  double solid_area_initial_ = 0;
  std::optional<analysis::SampleReference> ref_;
  std::optional<analysis::MotionReference> motion_ref_;  // taken at the start of the loading stage
  analysis::SieveSeries sieves_;
  analysis::GradingCurve initial_grading_;
  PeakFigures peak_;
  QuasiStaticRecord quasi_static_;
  double strain_ = 0;
  std::int64_t last_row_ = -1;
  std::int64_t n_events_ = 0;
  std::vector<std::int64_t> fragment_lifetimes_;
  std::int64_t last_vtk_ = -1;
  ProgressMeter meter_;
  std::function<bool()> stop_requested_;  // empty: SIGINT or SIGTERM
};

// psd_*.csv: sieve_size_m, percent_passing.
std::string grading_csv(const analysis::GradingCurve& g);

}  // namespace talus::app
