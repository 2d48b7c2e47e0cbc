#include "protocols/crusher.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geometry/split.hpp"
#include "geometry/splittable.hpp"

namespace talus::protocols {
namespace {

// Whether a cut may replace its parent: both parts at least the comminution limit wide and within the
// vertex cap (METHOD.md section 9).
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

Crusher::Crusher(const BreakageConfig& config) : config_(config) {}

CrusherState Crusher::save() const {
  CrusherState s;
  s.n_vetoed = n_vetoed_;
  s.n_mesh_failures = n_mesh_failures_;
  s.vetoed_ids.assign(vetoed_ids_.begin(), vetoed_ids_.end());
  std::sort(s.vetoed_ids.begin(), s.vetoed_ids.end());
  s.unmeshable_ids.assign(unmeshable_.begin(), unmeshable_.end());
  std::sort(s.unmeshable_ids.begin(), s.unmeshable_ids.end());
  return s;
}

void Crusher::load(const CrusherState& s) {
  n_vetoed_ = s.n_vetoed;
  n_mesh_failures_ = s.n_mesh_failures;
  vetoed_ids_ = {s.vetoed_ids.begin(), s.vetoed_ids.end()};
  unmeshable_ = {s.unmeshable_ids.begin(), s.unmeshable_ids.end()};
  known_.clear();
}

void Crusher::gather(const dem::World& world) {
  const dem::Particles& p = world.particles();
  const std::size_t n = p.size_n();
  // Counts, offsets, then the loads in the order the contacts come: each particle's loads are its
  // particle contacts in list order, then its wall contacts (the order build_load_case's stable sort
  // sees).
  start_.assign(n + 1, 0);
  for (const dem::Contact& c : world.contacts()) ++start_[c.j + 1], ++start_[c.i + 1];
  for (const dem::WallContact& c : world.wall_contacts()) ++start_[c.i + 1];
  for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
  loads_.resize(start_[n]);
  fill_.assign(start_.begin(), start_.end() - 1);
  // Contact data into particle i's body frame: x_body = R(-theta) (x - x_i), the rotation once per
  // particle.
  to_body_.resize(n);
  for (std::size_t i = 0; i < n; ++i) to_body_[i] = {std::cos(p.angle[i]), -std::sin(p.angle[i])};
  auto add = [&](std::uint32_t i, const dem::ContactGeometry& g, Vec2 force) {
    const double c = to_body_[i].x;
    const double s = to_body_[i].y;
    auto local = [&](Vec2 x) { return rotate(x - p.position[i], c, s); };
    loads_[fill_[i]++] = {local(g.point), rotate(force, c, s), local(g.zone_a), local(g.zone_b)};
  };
  for (const dem::Contact& c : world.contacts()) {
    add(c.j, c.geom, c.force);
    add(c.i, c.geom, -c.force);
  }
  for (const dem::WallContact& c : world.wall_contacts()) add(c.i, c.geom, c.force);
  candidates_.clear();
  known_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t count = start_[i + 1] - start_[i];
    if (p.motion[i] != dem::Motion::kFree) continue;
    if (static_cast<int>(count) < config_.min_contacts) continue;
    if (known_[i].id != p.id[i]) {  // else it passed both tests when it was given its model (known_)
      if (unmeshable_.count(p.id[i])) continue;
      if (skip_unsplittable_ && vetoed_ids_.count(p.id[i]) && never_splits(p, i)) continue;
    }
    candidates_.push_back({i, start_[i], count});
  }
}

// Proven on the body-frame outline; the crusher cuts the world-frame one, whose widths differ by the
// round-off of the world coordinates, far inside the certificate's margin of 1e-9 min_fragment_size while
// the sample lies within ~1e5 particle sizes of the origin.
bool Crusher::never_splits(const dem::Particles& p, std::uint32_t i) {
  const std::int64_t id = p.id[i];
  const auto it = never_splits_.find(id);
  if (it != never_splits_.end()) return it->second;
  const bool no = splittable(p.local(i), config_.min_fragment_size) == Splittable::kNo;
  never_splits_.emplace(id, no);
  if (no) {
    ++n_unsplittable_;
    models_.erase(id);  // never analysed again
    known_[i] = {};
  }
  return no;
}

void Crusher::build_missing_models(const dem::World& world) {
  const dem::Particles& p = world.particles();
  // One look-up per candidate: its model, or a place in the list of those to build.
  std::vector<std::uint32_t> missing;
  std::vector<std::size_t> slot_of_missing;
  bodies_.resize(candidates_.size());
  for (std::size_t k = 0; k < candidates_.size(); ++k) {
    const std::uint32_t i = candidates_[k].index;
    if (known_[i].id == p.id[i]) {
      bodies_[k] = known_[i].body;
      continue;
    }
    const auto it = models_.find(p.id[i]);
    bodies_[k] = it == models_.end() ? nullptr : it->second.get();
    if (bodies_[k])
      known_[i] = {p.id[i], bodies_[k]};
    else
      missing.push_back(i), slot_of_missing.push_back(k);
  }
  std::vector<std::unique_ptr<Body>> built(missing.size());
  const auto n = static_cast<std::ptrdiff_t>(missing.size());
  // Meshing and factorising are independent per particle; each result goes to its own slot.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    try {
      built[k] = std::make_unique<Body>(p.local(missing[k]), config_.model);
    } catch (const std::exception&) {
      built[k].reset();  // a sliver CGAL cannot mesh well: left whole, counted below
    }
  }
  for (std::size_t k = 0; k < missing.size(); ++k) {
    const std::int64_t id = p.id[missing[k]];
    if (built[k]) {
      bodies_[slot_of_missing[k]] = built[k].get();
      known_[missing[k]] = {id, built[k].get()};
      models_.emplace(id, std::move(built[k]));
    } else {
      unmeshable_.emplace(id, 1);
      ++n_mesh_failures_;
      ++last_.mesh_failures;
    }
  }
}

std::vector<BreakEvent> Crusher::check(dem::World& world, double axial_strain) {
  last_ = CheckStats{};
  // 1. Contact loads of every candidate, in its body frame; FE models for the newcomers.
  gather(world);
  build_missing_models(world);
  // 2. Every candidate analysed (screened), in parallel.
  evaluate();
  // 3. The cuts of the particles that break, in index order; vetoes counted.
  std::vector<dem::Split> splits;
  std::vector<BreakEvent> events = cut(world, axial_strain, splits);
  // 4. The topology change, after the loop that found it.
  apply(world, splits, events);
  return events;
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
    if (screening_ && (k + 1) % kChunk != 0 && k + 1 < n && bodies_[k + 1])
      screen::prefetch(bodies_[k + 1]->model, bodies_[k + 1]->bounds, bodies_[k + 1]->reference);
    if (screening_ && k + 2 < n && bodies_[k + 2])
      screen::prefetch_fields(bodies_[k + 2]->model, bodies_[k + 2]->bounds, bodies_[k + 2]->reference);
    decisions_[k] =
        evaluate(static_cast<std::size_t>(k), scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
  }
}

screen::Outcome Crusher::evaluate(std::size_t k, screen::Scratch& scratch) {
  Body* body = bodies_[k];
  if (!body) return {};
  const auto loads = loads_of(candidates_[k]);
  if (screening_)
    return screen::analyse(body->model, body->bounds, loads, config_.params, scratch, body->reference);
  return {breakage::analyse(body->model, loads, config_.params, scratch.analysis), 0};
}

std::vector<BreakEvent> Crusher::cut(dem::World& world, double axial_strain,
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
      if (vetoed_ids_.insert(p.id[i]).second) ++n_vetoed_;
      known_[i] = {};  // the next gather asks whether any cut could split it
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
    models_.erase(ids[k].parent);
    vetoed_ids_.erase(ids[k].parent);
    never_splits_.erase(ids[k].parent);
  }
}

}  // namespace talus::protocols
