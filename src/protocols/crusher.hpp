#pragma once
// Breakage inside the DEM: every loaded particle analysed by its cached FE model under its current
// contact forces; particles that meet the criterion are split along their breakage line after the
// evaluation pass (METHOD.md sections 5-9).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "breakage/analyse.hpp"
#include "dem/world.hpp"
#include "fem/body_model.hpp"
#include "protocols/case.hpp"
#include "protocols/state.hpp"
#include "screen/screen.hpp"

namespace talus::protocols {

// One breakage event, as breaks.csv reports it (world coordinates, SI).
struct BreakEvent {
  std::int64_t step = 0;
  double axial_strain = 0;
  std::int64_t parent_id = 0;
  std::int64_t child_a_id = 0;
  std::int64_t child_b_id = 0;
  int generation = 0;  // of the parent
  double rat = 0;
  double ind = 0;
  breakage::FailureMode first_mode = breakage::FailureMode::kNone;
  double first_sf = 0;
  Vec2 line_point;
  Vec2 line_direction;
  double area_parent = 0;  // m^2
  double area_a = 0;
  double area_b = 0;
};

struct CheckStats {
  int analysed = 0;  // particles analysed in the last check (including the screened ones)
  int screened = 0;  // of which the breakage screen proved that they cannot break
  // of which each level of the screen's proof settled (screen::Outcome::level 1 .. screen::kLevels)
  int screened_level[screen::kLevels] = {};
  int breaking = 0;       // that met the criterion
  int vetoed = 0;         // whose split was vetoed (comminution limit, sliver, vertex cap, no cut)
  int mesh_failures = 0;  // that could not be meshed (counted, left whole)
};

class Crusher {
 public:
  explicit Crusher(const BreakageConfig& config);

  // Analyses every free particle with at least `min_contacts` contacts and splits those that break.
  // The analysis runs in parallel; its result does not depend on the thread count.
  std::vector<BreakEvent> check(dem::World& world, double axial_strain);

  const CheckStats& last() const { return last_; }
  // The breakage screen (screen/screen.hpp) is on by default; it never changes a decision, so turning
  // it off only serves comparisons.
  void set_screening(bool on) { screening_ = on; }
  // A vetoed particle that no straight cut could split into two parts of at least min_fragment_size
  // (geometry/splittable.hpp proves it from the shape alone) is vetoed at every later check whatever its
  // loads, so it is not analysed again and its FE model is released. On by default; like the screen it
  // changes no result, so turning it off only serves comparisons.
  void set_unsplittable_skip(bool on) { skip_unsplittable_ = on; }
  // Totals over every check: particles analysed, and of those screened.
  std::int64_t n_analysed() const { return n_analysed_; }
  std::int64_t n_screened() const { return n_screened_; }
  std::int64_t n_screened_at_level(int level) const { return n_screened_level_[level - 1]; }  // 1 .. kLevels
  // Particles whose split was vetoed at least once (each counted once, however often it is re-analysed).
  std::int64_t n_vetoed() const { return n_vetoed_; }
  std::int64_t n_mesh_failures() const { return n_mesh_failures_; }
  // Vetoed particles seen so far that no cut can split (no longer analysed).
  std::int64_t n_unsplittable() const { return n_unsplittable_; }
  std::size_t n_models() const { return models_.size(); }
  // The bookkeeping a checkpoint keeps, and its restoration.
  CrusherState save() const;
  void load(const CrusherState& s);

 private:
  // A particle's cached FE model with the screen's bounds of it (built by the model's constructor, so
  // declared first), and what the screen keeps of its last full analysis.
  struct Body {
    Body(std::span<const Vec2> polygon, const fem::BodyModelOptions& options)
        : model(polygon, options, screen::Bounds::into(bounds)) {}
    screen::Bounds bounds;
    fem::BodyModel model;
    screen::Reference reference;
  };
  struct Candidate {
    std::uint32_t index;
    std::uint32_t begin;  // its loads: loads_[begin, begin + count), body frame
    std::uint32_t count;
  };
  void gather(const dem::World& world);
  bool never_splits(const dem::Particles& p, std::uint32_t i);
  void build_missing_models(const dem::World& world);
  void evaluate();
  screen::Outcome evaluate(std::size_t k, screen::Scratch& scratch);
  std::vector<BreakEvent> cut(dem::World& world, double axial_strain, std::vector<dem::Split>& splits);
  void apply(dem::World& world, std::span<const dem::Split> splits, std::vector<BreakEvent>& events);
  std::span<const breakage::ContactLoad> loads_of(const Candidate& c) const {
    return {loads_.data() + c.begin, c.count};
  }

  BreakageConfig config_;
  std::unordered_map<std::int64_t, std::unique_ptr<Body>> models_;  // by particle id
  std::unordered_map<std::int64_t, int> unmeshable_;                // ids that failed to mesh
  std::unordered_set<std::int64_t> vetoed_ids_;
  // Vetoed ids: whether no cut can split the particle (a function of its shape alone, so a resumed run
  // finds the same verdicts again).
  std::unordered_map<std::int64_t, bool> never_splits_;
  std::vector<screen::Scratch> scratch_;  // one per thread
  // The last check's contact loads by particle (kept between checks so their storage is reused).
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> fill_;
  std::vector<breakage::ContactLoad> loads_;
  std::vector<Vec2> to_body_;  // per particle (cos theta, -sin theta): the rotation into its body frame
  std::vector<Candidate> candidates_;
  std::vector<Body*> bodies_;  // per candidate (null: no model)
  // Per particle index, the particle last given its model there: while the index still holds that id,
  // the particle has the model, is not unmeshable, and was not vetoed since (a veto clears the entry),
  // so gather and build_missing_models need none of their hash look-ups for it. Ids are never reused.
  struct Known {
    std::int64_t id = -1;
    Body* body = nullptr;
  };
  std::vector<Known> known_;
  std::vector<screen::Outcome> decisions_;
  CheckStats last_;
  bool screening_ = true;
  bool skip_unsplittable_ = true;
  std::int64_t n_unsplittable_ = 0;
  std::int64_t n_vetoed_ = 0;
  std::int64_t n_mesh_failures_ = 0;
  std::int64_t n_analysed_ = 0;
  std::int64_t n_screened_ = 0;
  std::int64_t n_screened_level_[screen::kLevels] = {};
};

}  // namespace talus::protocols
