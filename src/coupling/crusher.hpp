#pragma once
// The DEM-FE coupling (docs/fem.md): at each check every loaded particle of the DEM world is
// analysed by its own FE model under its current contact forces, and the particles that meet the
// criterion are split along their breakage line. A check is one sequence:
//   1. gather    each candidate's contacts (World::contacts_of: the free particles with at least
//                min_contacts contacts, less those that cannot be meshed or can never split, and the
//                fragments still settling) as loads in its body frame, in the order of the World's
//                contact lists;
//   2. model     an FE model (with the screen's bounds) for each candidate that has none yet, in parallel;
//   3. evaluate  every candidate's decision, in parallel: the breakage screen in front of the analysis
//                (screen::analyse), or the analysis alone (breakage::analyse). Each decision depends only
//                on its own particle and its own history, so the result does not depend on the threads;
//   4. cut       the particles that break cut along their line, in index order, each cut checked against
//                the comminution limit and the vertex cap (a vetoed particle stays whole);
//   5. apply     the splits, as one topology change after the loop that found them
//                (World::apply_splits), and the parents' records dropped.
// Everything kept between checks (FE models, screen references, vetoes) is keyed by the particles'
// stable ids.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "breakage/analyse.hpp"
#include "coupling/config.hpp"
#include "coupling/state.hpp"
#include "dem/world.hpp"
#include "fem/body_model.hpp"
#include "screen/screen.hpp"

namespace talus::coupling {

// One breakage event, as breaks.csv reports it (world coordinates, SI).
struct BreakEvent {
  std::int64_t step = 0;
  double axial_strain = 0;
  std::int64_t parent_id = 0;
  std::int64_t child_a_id = 0;
  std::int64_t child_b_id = 0;
  int generation = 0;                  // of the parent
  std::int64_t parent_birth_step = 0;  // the step the parent was made at (0: an original)
  double parent_angle = 0.0;  // rad: the parent's angle when it broke (its fragments start at angle 0)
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
  int settling = 0;       // fragments with enough contacts left out because they are still settling
};

// One contact period of a mass m (kg, as the DEM integrates it: mass scaling included) on the normal
// contact spring kn (N/m), pi sqrt(m / kn), in steps of dt (s), rounded up: the half period of the
// oscillation m x'' = -kn x, the time a contact takes to load and unload. It is the expression behind the
// DEM's time step (dt = c 2 sqrt(m_min / kn), dem/world.cpp), with the same kn for either normal law.
std::int64_t contact_period_steps(double mass, double kn, double dt);

class Crusher {
 public:
  explicit Crusher(const BreakageConfig& config);

  // One check of the world (the sequence above): returns the breakage events of the splits applied.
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
  std::size_t n_models() const;
  // The ids of the last check's candidates (the particles gathered for analysis), in index order.
  std::vector<std::int64_t> candidate_ids() const;
  // Whether particle i may be analysed at the world's current step: an original always, a fragment once
  // it has been integrated for fragment_settle_steps steps since its birth.
  bool settled(const dem::World& world, std::uint32_t i) const;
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
  // What the coupling keeps of one particle between checks.
  struct Record {
    std::unique_ptr<Body> body;  // its FE model (null: not built yet, or released)
    bool unmeshable = false;     // could not be meshed: left whole, never analysed again
    bool vetoed = false;         // a split of it was vetoed
    // For a vetoed particle: whether no cut can split it (a function of its shape alone, so a resumed
    // run finds the same verdicts again); -1 not yet asked.
    int never_splits = -1;
  };
  struct Candidate {
    std::uint32_t index;  // the particle's index in the world (of this check)
    std::int64_t id;
    std::uint32_t begin;  // its loads: loads_[begin, begin + count), body frame
    std::uint32_t count;
    Body* body;  // null: no model
  };

  void gather(const dem::World& world);
  bool never_splits(const dem::Particles& p, std::uint32_t i, Record& r);
  void build_missing_models(const dem::World& world);
  void evaluate();
  screen::Outcome evaluate(const Candidate& c, screen::Scratch& scratch);
  std::vector<BreakEvent> cut(const dem::World& world, double axial_strain, std::vector<dem::Split>& splits);
  void apply(dem::World& world, std::span<const dem::Split> splits, std::vector<BreakEvent>& events);
  std::span<const breakage::ContactLoad> loads_of(const Candidate& c) const {
    return {loads_.data() + c.begin, c.count};
  }
  Record& record(std::int64_t id);

  BreakageConfig config_;
  // Per particle id: ids are stable, never reused, and below World::next_id(), so a table indexed by
  // them costs one slot per particle ever made and no hashing.
  std::vector<Record> records_;
  std::vector<screen::Scratch> scratch_;  // one per thread
  // The last check's candidates, their loads and decisions (kept so their storage is reused).
  std::vector<Candidate> candidates_;
  std::vector<breakage::ContactLoad> loads_;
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

}  // namespace talus::coupling
