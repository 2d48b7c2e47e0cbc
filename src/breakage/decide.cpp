// Element safety, Rat, the breakage line, Ind and the decision on solved FE stresses.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "breakage/analyse.hpp"
#include "core/simd.hpp"
#include "fem/stress.hpp"

namespace talus::breakage {
namespace {

// Principal stresses and safety of n elements (compression positive): the kernel safety() per element.
// Its selects leave the loop without a branch, so that it vectorises (for a = 0.5; std::pow does not).
template <class Root>
inline void element_safety(int n, const double* __restrict sxx, const double* __restrict syy,
                           const double* __restrict sxy, const double* __restrict fac,
                           const double* __restrict inv_fac, const HoekBrown rock, Root root,
                           ElementState& out) {
  double* __restrict s1 = out.sigma1.data();
  double* __restrict s3 = out.sigma3.data();
  FailureMode* __restrict mode = out.mode.data();
  double* __restrict sf = out.sf.data();
  // The arrays do not overlap (the restrict qualifiers say so, but do not survive inlining).
#pragma GCC ivdep
  for (int e = 0; e < n; ++e) {
    const fem::PrincipalPair p = fem::principal_pair(sxx[e], syy[e], sxy[e]);
    s1[e] = p.sigma1;
    s3[e] = p.sigma3;
    const ElementSafety r = safety(element_strength(rock, fac[e], inv_fac[e]), p.sigma1, p.sigma3, root);
    mode[e] = r.mode;
    sf[e] = r.sf;
  }
}

// a = 0.5, cloned for AVX2 and AVX-512: this runs for every element of every particle at every check.
TALUS_SIMD_CLONES void element_safety_sqrt(int n, const double* sxx, const double* syy, const double* sxy,
                                           const double* fac, const double* inv_fac, const HoekBrown rock,
                                           ElementState& out) {
  element_safety(n, sxx, syy, sxy, fac, inv_fac, rock, SquareRoot{}, out);
}

// The first element with the smallest SF (the one a scan with a strict `<` keeps), -1 if every SF is
// infinite or NaN. New minima are rare in a scan, so the branch is well predicted.
int first_smallest(int n, const double* sf) {
  int first = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int e = 0; e < n; ++e) {
    if (sf[e] < best) best = sf[e], first = e;
  }
  return first;
}

// The plastic elements (SF < 1) in ascending order, with their centroids and weights
// 1 / max(SF, weight_floor) (docs/fem.md): a
// branch-free pass marks them in a bit mask, and only the marked ones are visited (a branch per element
// mispredicts at every plastic one, and a branch-free compaction chains every store to the previous
// comparison).
void collect_plastic(const fem::BodyModel& model, const double* __restrict sf, double weight_floor,
                     Scratch& scratch) {
  const int ne = model.n_elements();
  const int nw = (ne + 63) / 64;
  std::vector<std::uint64_t>& mask = scratch.plastic_mask;
  mask.assign(static_cast<std::size_t>(nw), 0);
  std::uint64_t* __restrict bits = mask.data();
  int n = 0;
  for (int w = 0; w < nw; ++w) {
    const int lo = 64 * w, hi = std::min(ne, lo + 64);
    std::uint64_t m = 0;  // in a register: an |= into memory would chain every element to the last
    for (int e = lo; e < hi; ++e) m |= static_cast<std::uint64_t>(sf[e] < 1.0) << (e - lo);
    bits[w] = m;
    n += std::popcount(m);
  }
  scratch.points.resize(n);
  scratch.weights.resize(n);
  scratch.plastic.resize(n);
  const Vec2* __restrict centroids = model.centroids().data();
  Vec2* __restrict points = scratch.points.data();
  double* __restrict weights = scratch.weights.data();
  int* __restrict plastic = scratch.plastic.data();
  int k = 0;
  for (int w = 0; w < nw; ++w) {
    for (std::uint64_t m = bits[w]; m != 0; m &= m - 1) {
      const int e = 64 * w + std::countr_zero(m);
      points[k] = centroids[e];
      weights[k] = 1.0 / std::max(sf[e], weight_floor);
      plastic[k] = e;
      ++k;
    }
  }
}

// Safety of every element, compression positive, and the plastic ones collected. Returns the index of
// the smallest SF (-1 if none).
int evaluate_elements(const fem::BodyModel& model, const BreakageParams& params, Scratch& scratch) {
  const int ne = model.n_elements();
  ElementState& es = scratch.elements;
  es.sigma1.resize(ne);
  es.sigma3.resize(ne);
  es.mode.resize(ne);
  es.sf.resize(ne);
  const auto& ws = scratch.ws;
  const double* fac = model.strength_factors().data();
  const double* inv_fac = model.inverse_strength_factors().data();
  if (params.rock.a == 0.5)
    element_safety_sqrt(ne, ws.sxx.data(), ws.syy.data(), ws.sxy.data(), fac, inv_fac, params.rock, es);
  else
    element_safety(ne, ws.sxx.data(), ws.syy.data(), ws.sxy.data(), fac, inv_fac, params.rock,
                   Power{params.rock.a}, es);
  // Then the smallest SF, then the plastic elements, each in its own pass.
  const int first = first_smallest(ne, es.sf.data());
  collect_plastic(model, es.sf.data(), params.weight_floor, scratch);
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
  // Areas only when Rat and Ind count them (the sums are dependent additions, one per element).
  const bool by_area = params.count_by_area;
  double plastic_area = 0.0;
  if (by_area)
    for (int e : scratch.plastic) plastic_area += areas[e];
  d.n_plastic = static_cast<int>(scratch.points.size());
  d.rat = by_area ? plastic_area / model.area() : static_cast<double>(d.n_plastic) / d.n_elements;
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
  // Signed distances once per node, then each element's sign test (crosses() per element would redo
  // every shared node).
  const auto& nodes = model.mesh().nodes;
  auto& dist = scratch.weights;  // the weights are no longer needed
  dist.resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) dist[i] = cross(line->direction, nodes[i] - line->point);
  double crossed_area = 0.0;
  for (int e = 0; e < d.n_elements; ++e) {
    const auto& t = model.mesh().elements[e];
    const double a = dist[t[0]], b = dist[t[1]], c = dist[t[2]];
    const double lo = std::min(a, std::min(b, c)), hi = std::max(a, std::max(b, c));
    // Arithmetic instead of a branch (about a tenth of the elements cross, unpredictably): 1 * area is
    // the area, 0 * area is +0, which leaves the sum unchanged (it starts at +0).
    const int crossed = static_cast<int>(lo < 0.0) & static_cast<int>(hi > 0.0);
    d.n_crossed += crossed;
    if (by_area) crossed_area += static_cast<double>(crossed) * areas[e];
  }
  if (d.n_crossed > 0)
    d.ind = by_area ? plastic_area / crossed_area : static_cast<double>(d.n_plastic) / d.n_crossed;
  const bool by_rat = d.rat >= params.rat_f;
  const bool by_ind = d.ind >= params.ind_f;
  d.breaks = params.criterion == Criterion::kRat   ? by_rat
             : params.criterion == Criterion::kInd ? by_ind
                                                   : by_rat && by_ind;
  return d;
}

}  // namespace talus::breakage
