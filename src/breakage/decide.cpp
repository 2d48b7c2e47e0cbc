// Element safety, Rat, the breakage line, Ind and the decision on solved FE stresses.
#include <algorithm>
#include <cmath>
#include <limits>

#include "breakage/analyse.hpp"
#include "fem/stress.hpp"

namespace talus::breakage {
namespace {

// Safety of every element, compression positive. Returns the index of the smallest SF (-1 if none).
int evaluate_elements(const fem::BodyModel& model, const BreakageParams& params, Scratch& scratch) {
  const int ne = model.n_elements();
  ElementState& es = scratch.elements;
  es.sigma1.resize(ne);
  es.sigma3.resize(ne);
  es.mode.resize(ne);
  es.sf.resize(ne);
  const auto& ws = scratch.ws;
  const auto strength = model.strength_factors();
  int first = -1;
  double best = std::numeric_limits<double>::infinity();
  HoekBrown hb = params.rock;
  for (int e = 0; e < ne; ++e) {
    hb.sigma_c = params.rock.sigma_c * strength[e];
    // Principal stresses inline (compression positive = minus the internal tension-positive values);
    // sqrt of the sum of squares rather than std::hypot, which is several times slower.
    const double mean = -0.5 * (ws.sxx[e] + ws.syy[e]);
    const double half = -0.5 * (ws.sxx[e] - ws.syy[e]);
    const double r = std::sqrt(half * half + ws.sxy[e] * ws.sxy[e]);
    es.sigma1[e] = mean + r;
    es.sigma3[e] = mean - r;
    const ElementSafety s = safety(hb, es.sigma1[e], es.sigma3[e]);
    es.mode[e] = s.mode;
    es.sf[e] = s.sf;
    if (s.sf < best) best = s.sf, first = e;
  }
  return first;
}

FirstPlastic describe_first(const fem::BodyModel& model, const BreakageParams& params, const Scratch& scratch,
                            int e) {
  FirstPlastic f;
  if (e < 0) return f;
  const auto& ws = scratch.ws;
  const fem::Principal p = fem::principal_compression_positive(ws.sxx[e], ws.syy[e], ws.sxy[e]);
  const double sigma_c = params.rock.sigma_c * model.strength_factors()[e];
  const double s3n =
      params.friction_stress == FrictionStress::kElement ? std::max(p.sigma3, 0.0) / sigma_c : 0.0;
  HoekBrown hb = params.rock;
  hb.sigma_c = sigma_c;
  f.element = e;
  f.mode = scratch.elements.mode[e];
  f.sf = scratch.elements.sf[e];
  f.centroid = model.centroids()[e];
  f.theta1 = p.theta1;
  f.friction_angle = friction_angle(hb, s3n);
  return f;
}

}  // namespace

BreakageDecision decide(const fem::BodyModel& model, const BreakageParams& params, Scratch& scratch) {
  BreakageDecision d;
  d.analysed = true;
  d.n_elements = model.n_elements();
  const int first = evaluate_elements(model, params, scratch);
  d.first = describe_first(model, params, scratch, first);
  const auto areas = model.areas();
  const auto& es = scratch.elements;
  scratch.points.clear();
  scratch.weights.clear();
  double plastic_area = 0.0;
  for (int e = 0; e < d.n_elements; ++e) {
    if (!(es.sf[e] < 1.0)) continue;
    scratch.points.push_back(model.centroids()[e]);
    scratch.weights.push_back(1.0 / es.sf[e]);
    plastic_area += areas[e];
  }
  d.n_plastic = static_cast<int>(scratch.points.size());
  d.rat =
      params.count_by_area ? plastic_area / model.area() : static_cast<double>(d.n_plastic) / d.n_elements;
  for (std::size_t i = 0; i < scratch.ws.gb.size(); i += 2)
    d.load_sum += Vec2{scratch.ws.gb[i], scratch.ws.gb[i + 1]};
  d.load_sum += model.body_force(scratch.ws);
  if (d.n_plastic == 0) return d;

  std::array<double, 2> dirs{};
  const int nd = failure_directions(d.first.mode, d.first.theta1, d.first.friction_angle, dirs);
  const Fits fits = fit_lines(scratch.points, scratch.weights);
  std::optional<Line> line = choose_fit(fits, std::span<const double>(dirs.data(), nd));
  if (line) {
    d.line_source = LineSource::kFit;
  } else {
    // One plastic element (or all at one point): the line through it along its (first) failure direction.
    line = line_through(d.n_plastic == 1 ? scratch.points[0] : fits.mean, dirs[0]);
    d.line_source = LineSource::kSingleElement;
  }
  d.line = line;
  double crossed_area = 0.0;
  for (int e = 0; e < d.n_elements; ++e)
    if (crosses(model, e, *line)) ++d.n_crossed, crossed_area += areas[e];
  if (d.n_crossed > 0)
    d.ind =
        params.count_by_area ? plastic_area / crossed_area : static_cast<double>(d.n_plastic) / d.n_crossed;
  const bool by_rat = d.rat >= params.rat_f;
  const bool by_ind = d.ind >= params.ind_f;
  d.breaks = params.criterion == Criterion::kRat   ? by_rat
             : params.criterion == Criterion::kInd ? by_ind
                                                   : by_rat && by_ind;
  return d;
}

}  // namespace talus::breakage
