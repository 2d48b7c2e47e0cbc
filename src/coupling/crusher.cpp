#include "coupling/crusher.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "coupling/body_loads.hpp"
#include "geometry/split.hpp"
#include "geometry/splittable.hpp"

namespace talus::coupling {
namespace {

// Whether a cut may replace its parent: both parts at least the comminution limit wide and within the
// vertex cap (docs/fem.md).
bool cut_allowed(const std::optional<SplitResult>& cut, const BreakageConfig& config) {
  return cut && min_feret_width(cut->left) >= config.min_fragment_size &&
         min_feret_width(cut->right) >= config.min_fragment_size &&
         static_cast<int>(cut->left.size()) <= config.max_vertices &&
         static_cast<int>(cut->right.size()) <= config.max_vertices;
}

// The breaks.csv row of particle i cut along the line (point, dir) into `cut` (world frame); the
// daughters' ids are set once the split is applied.
BreakEvent break_event(const dem::World& world, std::uint32_t i, double axial_strain,
                       const breakage::BreakageDecision& d, Vec2 point, Vec2 dir, const SplitResult& cut) {
  const dem::Particles& p = world.particles();
  BreakEvent e;
  e.step = world.step_count();
  e.axial_strain = axial_strain;
  e.parent_id = p.id[i];
  e.generation = p.generation[i];
  e.parent_birth_step = p.birth_step[i];
  e.parent_angle = p.angle[i];
  e.rat = d.rat;
  e.ind = d.ind;
  e.first_mode = d.first.mode;
  e.first_sf = d.first.sf;
  e.line_point = point;
  e.line_direction = dir;
  e.area_parent = p.area[i];
  e.area_a = area(cut.left);
  e.area_b = area(cut.right);
  return e;
}

}  // namespace

std::int64_t contact_period_steps(double mass, double kn, double dt) {
  return static_cast<std::int64_t>(std::ceil(std::numbers::pi * std::sqrt(mass / kn) / dt));
}

Crusher::Crusher(const BreakageConfig& config) : config_(config) {}

bool Crusher::settled(const dem::World& world, std::uint32_t i) const {
  const dem::Particles& p = world.particles();
  if (p.generation[i] == 0) return true;
  // With the current time step: it changes only when a split makes a lighter particle (and not at all
  // while mass scaling floors the masses), and a resumed run restores it, so the verdict is the same.
  const std::int64_t wait = config_.fragment_settle_steps >= 0
                                ? config_.fragment_settle_steps
                                : contact_period_steps(p.mass[i], world.params().contact.kn, world.dt());
  return world.step_count() - p.birth_step[i] >= wait;
}

std::vector<std::int64_t> Crusher::candidate_ids() const {
  std::vector<std::int64_t> ids;
  for (const Candidate& c : candidates_) ids.push_back(c.id);
  return ids;
}

Crusher::Record& Crusher::record(std::int64_t id) {
  const auto slot = static_cast<std::size_t>(id);
  if (slot >= records_.size()) records_.resize(slot + 1);
  return records_[slot];
}

std::size_t Crusher::n_models() const {
  return static_cast<std::size_t>(
      std::count_if(records_.begin(), records_.end(), [](const Record& r) { return r.body != nullptr; }));
}

CrusherState Crusher::save() const {
  CrusherState s;
  s.n_vetoed = n_vetoed_;
  s.n_mesh_failures = n_mesh_failures_;
  for (std::size_t id = 0; id < records_.size(); ++id) {
    if (records_[id].vetoed) s.vetoed_ids.push_back(static_cast<std::int64_t>(id));
    if (records_[id].unmeshable) s.unmeshable_ids.emplace_back(static_cast<std::int64_t>(id), 1);
  }
  return s;
}

void Crusher::load(const CrusherState& s) {
  n_vetoed_ = s.n_vetoed;
  n_mesh_failures_ = s.n_mesh_failures;
  records_.clear();
  for (std::int64_t id : s.vetoed_ids) record(id).vetoed = true;
  for (const auto& [id, failures] : s.unmeshable_ids) record(id).unmeshable = true;
}

std::vector<BreakEvent> Crusher::check(dem::World& world, double axial_strain) {
  last_ = CheckStats{};
  records_.resize(std::max(records_.size(), static_cast<std::size_t>(world.next_id())));
  gather(world);
  build_missing_models(world);
  evaluate();
  std::vector<dem::Split> splits;
  std::vector<BreakEvent> events = cut(world, axial_strain, splits);
  apply(world, splits, events);
  return events;
}

void Crusher::gather(const dem::World& world) {
  const dem::Particles& p = world.particles();
  candidates_.clear();
  loads_.clear();
  for (std::uint32_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] != dem::Motion::kFree) continue;
    const dem::ParticleContacts view = world.contacts_of(i);
    const auto count = static_cast<std::uint32_t>(view.contacts.size() + (view.wall_end - view.wall_begin));
    if (static_cast<int>(count) < config_.min_contacts) continue;
    if (!settled(world, i)) {
      ++last_.settling;
      continue;
    }
    Record& r = record(p.id[i]);
    if (r.unmeshable) continue;
    if (skip_unsplittable_ && r.vetoed && never_splits(p, i, r)) continue;
    const auto begin = static_cast<std::uint32_t>(loads_.size());
    append_body_loads(world, i, loads_);
    candidates_.push_back({i, p.id[i], begin, count, r.body.get()});
  }
}

// Proven on the body-frame outline; the crusher cuts the world-frame one, whose widths differ by the
// round-off of the world coordinates, far inside the certificate's margin of 1e-9 min_fragment_size while
// the sample lies within ~1e5 particle sizes of the origin.
bool Crusher::never_splits(const dem::Particles& p, std::uint32_t i, Record& r) {
  if (r.never_splits >= 0) return r.never_splits == 1;
  const bool no = splittable(p.local(i), config_.min_fragment_size) == Splittable::kNo;
  r.never_splits = no ? 1 : 0;
  if (no) {
    ++n_unsplittable_;
    r.body.reset();  // never analysed again
  }
  return no;
}

void Crusher::build_missing_models(const dem::World& world) {
  const dem::Particles& p = world.particles();
  std::vector<std::size_t> missing;  // candidates without a model
  for (std::size_t k = 0; k < candidates_.size(); ++k)
    if (!candidates_[k].body) missing.push_back(k);
  std::vector<std::unique_ptr<Body>> built(missing.size());
  const auto n = static_cast<std::ptrdiff_t>(missing.size());
  // Meshing and factorising are independent per particle; each result goes to its own slot.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    try {
      built[k] = std::make_unique<Body>(p.local(candidates_[missing[k]].index), config_.model);
    } catch (const std::exception&) {
      built[k].reset();  // a sliver CGAL cannot mesh well: left whole, counted below
    }
  }
  for (std::size_t k = 0; k < missing.size(); ++k) {
    Candidate& c = candidates_[missing[k]];
    Record& r = record(c.id);
    if (built[k]) {
      c.body = built[k].get();
      r.body = std::move(built[k]);
    } else {
      r.unmeshable = true;
      ++n_mesh_failures_;
      ++last_.mesh_failures;
    }
  }
}

void Crusher::evaluate() {
  // Every entry is written below (no model: none), so the vector is only sized, not cleared first.
  decisions_.resize(candidates_.size());
  scratch_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  const auto n = static_cast<std::ptrdiff_t>(candidates_.size());
  // Chunks of kChunk bodies in order, one thread each: a thread reads the screen reference (its vectors'
  // sizes) only of bodies in its own chunk, as another thread may be rewriting the rest. Every decision
  // depends only on its own particle and its own history, so the result does not depend on the threads.
  constexpr std::ptrdiff_t kChunk = 16;
#pragma omp parallel for schedule(dynamic, kChunk)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    // Memory hints (no effect on any result): the next body's screen data asked for now arrives while
    // this one is checked, and the fields of the body after it, which that request reads (addresses
    // only: the model is not written in this loop, and the reference is not read).
    const Body* next = k + 1 < n ? candidates_[k + 1].body : nullptr;
    const Body* after = k + 2 < n ? candidates_[k + 2].body : nullptr;
    if (screening_ && (k + 1) % kChunk != 0 && next)
      screen::prefetch(next->model, next->bounds, next->reference);
    if (screening_ && after) screen::prefetch_fields(after->model, after->bounds, after->reference);
    decisions_[k] = evaluate(candidates_[k], scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
  }
}

screen::Outcome Crusher::evaluate(const Candidate& c, screen::Scratch& scratch) {
  if (!c.body) return {};
  const auto loads = loads_of(c);
  if (screening_)
    return screen::analyse(c.body->model, c.body->bounds, loads, config_.params, scratch, c.body->reference);
  return {breakage::analyse(c.body->model, loads, config_.params, scratch.analysis), 0};
}

std::vector<BreakEvent> Crusher::cut(const dem::World& world, double axial_strain,
                                     std::vector<dem::Split>& splits) {
  const dem::Particles& p = world.particles();
  std::vector<BreakEvent> events;
  for (std::size_t k = 0; k < candidates_.size(); ++k) {
    const breakage::BreakageDecision& d = decisions_[k].decision;
    last_.analysed += d.analysed ? 1 : 0;
    last_.screened += decisions_[k].screened() ? 1 : 0;
    if (decisions_[k].screened()) ++last_.screened_level[decisions_[k].level - 1];
    if (!d.breaks || !d.line) continue;
    ++last_.breaking;
    const std::uint32_t i = candidates_[k].index;
    const double c = std::cos(p.angle[i]);
    const double s = std::sin(p.angle[i]);
    const Vec2 point = rotate(d.line->point, c, s) + p.position[i];
    const Vec2 dir = rotate(d.line->direction, c, s);
    auto cut = split_by_line(p.world(i), point, dir);
    if (!cut_allowed(cut, config_)) {
      // A vetoed particle stays whole and is analysed again at the next check (unless no cut could ever
      // split it: never_splits, in gather); it is counted once.
      ++last_.vetoed;
      Record& r = record(candidates_[k].id);
      if (!r.vetoed) ++n_vetoed_;
      r.vetoed = true;
      continue;
    }
    events.push_back(break_event(world, i, axial_strain, d, point, dir, *cut));
    splits.push_back({i, std::move(cut->left), std::move(cut->right)});
  }
  n_analysed_ += last_.analysed;
  n_screened_ += last_.screened;
  for (int l = 0; l < screen::kLevels; ++l) n_screened_level_[l] += last_.screened_level[l];
  return events;
}

void Crusher::apply(dem::World& world, std::span<const dem::Split> splits, std::vector<BreakEvent>& events) {
  const std::vector<dem::SplitIds> ids = world.apply_splits(splits);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    events[k].child_a_id = ids[k].a;
    events[k].child_b_id = ids[k].b;
    record(ids[k].parent) = Record{};  // the parent is gone: its model, veto and verdict with it
  }
}

}  // namespace talus::coupling
