#pragma once
// Breakage analysis of one body (docs/fem.md): contact loads -> FE stresses -> Hoek-Brown
// safety factors -> plastic elements, Rat, Ind, breakage line -> decision. The analysis of one body:
//
//   talus::fem::BodyModel model(polygon_in_body_frame, options);   // once per particle (cache it)
//   talus::breakage::Scratch scratch;                               // one per thread
//   BreakageDecision d = talus::breakage::analyse(model, contacts, params, scratch);
//
// `model` is only read, so any number of threads may analyse bodies (even the same body) at once, each
// with its own Scratch; the result does not depend on the thread count.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "breakage/hoek_brown.hpp"
#include "breakage/line_fit.hpp"
#include "breakage/params.hpp"
#include "breakage/patch_arc.hpp"
#include "core/vec2.hpp"
#include "fem/body_model.hpp"

namespace talus::breakage {

// Per-element results of the last analysis (compression positive), kept in the Scratch.
struct ElementState {
  std::vector<double> sigma1, sigma3;  // Pa
  std::vector<FailureMode> mode;
  std::vector<double> sf;  // safety factor (+inf when unstressed)
};

struct Scratch {
  fem::LoadCase load_case;
  fem::Workspace ws;
  ElementState elements;
  std::vector<Vec2> points;                 // plastic centroids
  std::vector<double> weights;              // 1 / max(SF, weight_floor)
  std::vector<int> plastic;                 // their element indices
  std::vector<std::uint64_t> plastic_mask;  // bit e: element e is plastic (decide's collection pass)
  std::vector<int> order;                   // the contacts by force (stable_order_by_force)
  std::vector<PatchArc> arcs;               // per contact, its patch's arc (patch_arcs)
};

struct FirstPlastic {
  int element = -1;  // the element with the smallest SF (reported even when SF >= 1)
  FailureMode mode = FailureMode::kNone;
  double sf = 0.0;
  Vec2 centroid;                // m
  double theta1 = 0.0;          // direction of its sigma1, rad
  double friction_angle = 0.0;  // rad (shear mode)
};

enum class LineSource { kNone, kFit, kSingleElement };

// Whether some contact force is not zero (NaN counts as not zero): build_load_case's test for a body
// with loads.
bool has_load(std::span<const ContactLoad> contacts);

// The contacts' order in a stable sort by the squared force (ties keep the contact order): `paper`
// pins the first two, `paper-roller` pins the first and rolls the second.
void stable_order_by_force(std::span<const ContactLoad> contacts, std::vector<int>& order);

struct BreakageDecision {
  bool analysed = false;  // false: no loads, or fewer than two contacts with `paper` or `paper-roller`
  bool breaks = false;
  bool support_fallback = false;  // paper(-roller) supports were singular: analysed with equilibrium
  int n_elements = 0;
  int n_plastic = 0;  // elements with SF < 1
  int n_crossed = 0;  // elements the breakage line passes through
  double rat = 0.0;   // plastic / all (by count or area)
  double ind = 0.0;   // plastic / crossed by the line (by count or area); 0 without a line
  LineSource line_source = LineSource::kNone;
  std::optional<Line> line;
  FirstPlastic first;
  Vec2 load_sum;  // sum of every load, reaction and body force on the FE body, N (~0)
};

// Full analysis of a body under contact loads: build_load_case(), then solve_and_decide().
BreakageDecision analyse(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                         const BreakageParams& params, Scratch& scratch);

// The two halves of analyse(). build_load_case() puts the contacts' loads and supports into
// scratch.load_case (paper: the two weakest contacts pinned, or pin + roller; paper-roller: the weakest
// pinned, the second weakest on a roller along the line joining them; equilibrium: all loads and the
// body's inertia), each contact's load over its patch arc (patch_arcs, or `arcs` when given: one per
// contact, as patch_arc() places them), and returns false when there is nothing to analyse
// (loads_to_analyse). solve_and_decide() solves that load case - either paper support falls back to
// equilibrium when its supports are singular - and decides.
bool loads_to_analyse(std::span<const ContactLoad> contacts, const BreakageParams& params);
bool build_load_case(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                     const BreakageParams& params, Scratch& scratch);
bool build_load_case(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                     std::span<const PatchArc> arcs, const BreakageParams& params, Scratch& scratch);
BreakageDecision solve_and_decide(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                                  const BreakageParams& params, Scratch& scratch);

// The breakage part alone, on stresses already in scratch.ws (from BodyModel::solve): element safety,
// Rat, the line, Ind and the decision. Used by `talus fea` with its own supports.
BreakageDecision decide(const fem::BodyModel& model, const BreakageParams& params, Scratch& scratch);

// Elements crossed by the line (some node strictly on each side).
bool crosses(const fem::BodyModel& model, int element, const Line& line);

}  // namespace talus::breakage
