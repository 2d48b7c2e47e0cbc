// Element safety, Rat, the breakage line, Ind and the decision on solved FE stresses.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "breakage/analyse.hpp"
#include "fem/simd.hpp"
#include "fem/stress.hpp"

namespace talus::breakage {
namespace {

// Principal stresses and safety factors of n elements for a = 0.5: the same arithmetic as safety()
// (tested to agree exactly), branch-free so that it vectorises; cloned for AVX2. Shear is marked by
// storing -SF - 1 (resolved by the caller). This runs for every element of every particle at every check.
TALUS_SIMD_CLONES void safety_sqrt(int n, const double* __restrict sxx, const double* __restrict syy,
                                   const double* __restrict sxy, const double* __restrict fac,
                                   const double* __restrict inv_fac, double sigma_c, double m_b, double s,
                                   double* __restrict s1, double* __restrict s3, double* __restrict sf) {
  const double st0 = -s * sigma_c / m_b;  // tensile strength of the intact rock, Pa
  const double k0 = m_b / sigma_c;
  const double inf = std::numeric_limits<double>::infinity();
  for (int e = 0; e < n; ++e) {
    const double mean = -0.5 * (sxx[e] + syy[e]);
    const double half = -0.5 * (sxx[e] - syy[e]);
    const double r = std::sqrt(half * half + sxy[e] * sxy[e]);
    const double a1 = mean + r, a3 = mean - r;
    s1[e] = a1;
    s3[e] = a3;
    const double sc = sigma_c * fac[e];
    const double st = st0 * fac[e];
    // Both quotients are computed unconditionally and then selected, so the loop has no branches.
    const double q_t = st / a3;
    const double sf_t = a3 < 0.0 ? q_t : inf;
    const double bracket = k0 * a3 * inv_fac[e] + s;
    const double root = std::sqrt(bracket > 0.0 ? bracket : 0.0);
    const double s1f = bracket <= 0.0 ? a3 : a3 + sc * root;
    const double q_s = (s1f > 0.0 ? s1f : 0.0) / a1;
    const double sf_s = (a1 > 0.0 && a3 > st) ? q_s : inf;
    sf[e] = sf_s < sf_t ? -sf_s - 1.0 : sf_t;
  }
}

// The encoded safety factors of safety_sqrt() decoded in place (shear: -SF - 1), each mode recorded
// (+infinity: none) and the floor applied to the others. Branch-free; cloned for AVX2.
TALUS_SIMD_CLONES void decode_modes(int n, double* __restrict sf, FailureMode* __restrict mode) {
  const double inf = std::numeric_limits<double>::infinity();
  for (int e = 0; e < n; ++e) {
    const double raw = sf[e];
    const bool shear = raw < 0.0;
    const double v = shear ? -raw - 1.0 : raw;
    const bool none = v == inf;
    mode[e] = none ? FailureMode::kNone : shear ? FailureMode::kShear : FailureMode::kTensile;
    sf[e] = none ? v : std::max(v, kSafetyFloor);
  }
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

// The plastic elements (SF < 1) in ascending order, with their centroids and weights 1 / SF: a
// branch-free pass marks them in a bit mask, and only the marked ones are visited (a branch per element
// mispredicts at every plastic one, and a branch-free compaction chains every store to the previous
// comparison).
void collect_plastic(const fem::BodyModel& model, const double* __restrict sf, Scratch& scratch) {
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
      weights[k] = 1.0 / sf[e];
      plastic[k] = e;
      ++k;
    }
  }
}

// Safety of every element when a != 0.5 (no closed form for the branch-free kernel): one element at a
// time through safety().
void safety_general(const fem::BodyModel& model, const BreakageParams& params, Scratch& scratch) {
  const auto& ws = scratch.ws;
  const auto strength = model.strength_factors();
  ElementState& es = scratch.elements;
  HoekBrown hb = params.rock;
  for (int e = 0; e < model.n_elements(); ++e) {
    hb.sigma_c = params.rock.sigma_c * strength[e];
    const fem::Principal p = fem::principal_compression_positive(ws.sxx[e], ws.syy[e], ws.sxy[e]);
    es.sigma1[e] = p.sigma1;
    es.sigma3[e] = p.sigma3;
    const ElementSafety s = safety(hb, p.sigma1, p.sigma3);
    es.mode[e] = s.mode;
    es.sf[e] = s.sf;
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
  const HoekBrown& rock = params.rock;
  if (rock.a == 0.5) {
    safety_sqrt(ne, ws.sxx.data(), ws.syy.data(), ws.sxy.data(), model.strength_factors().data(),
                model.inverse_strength_factors().data(), rock.sigma_c, rock.m_b, rock.s, es.sigma1.data(),
                es.sigma3.data(), es.sf.data());
    // Decode the modes and apply the floor (vectorised).
    decode_modes(ne, es.sf.data(), es.mode.data());
  } else {
    safety_general(model, params, scratch);
  }
  // Then the smallest SF, then the plastic elements, each in its own pass.
  const int first = first_smallest(ne, es.sf.data());
  collect_plastic(model, es.sf.data(), scratch);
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
