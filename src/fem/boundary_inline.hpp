#pragma once
// Inline definitions of fem::Boundary's hot paths: placing a contact's patch runs them for every contact
// at every check. Included by boundary.hpp; not an interface of its own.
#include <algorithm>
#include <cmath>

#include "fem/boundary.hpp"
#include "fem/branchless.hpp"

namespace talus::fem {

inline double fmod_positive(double s, double p) {
  if (s >= 0.0 && s < p) return s;
  if (s >= p && s < 2.0 * p) return s - p;
  if (s < 0.0 && s > -p) return s;
  return std::fmod(s, p);
}

// Contraction is off project-wide, so this rounds the same wherever it is inlined.
inline double Boundary::run_distance2(const Corner& c, Vec2 p, double& s) {
  const double t = clamp01(dot(p - c.at, c.edge) / c.length2);
  s = c.arc + t * c.run;
  return length_squared(c.at + t * c.edge - p);
}

inline int Boundary::edge_at(double s) const {
  // The last k with arc_[k] <= s, which std::upper_bound - 1 would find (arc_[0] = 0 <= s < arc_[nb]):
  // boundary nodes are nearly evenly spaced, so a proportional guess is a step or two away from it. In
  // the window of five edges [lo, lo + 5) around it, k is lo plus the number of arc_[lo + 1 .. lo + 4] at
  // or below s: independent loads and no branch, where stepping from the guess would chain them. Outside
  // the window, or for s outside [0, p) after the reduction: edge_search.
  const double p = perimeter();
  s = fmod_positive(s, p);
  if (s < 0.0) s += p;
  const int nb = n();
  if (nb >= 5 && s >= 0.0 && s < p) {
    const double* arc = arc_.data();
    const int k = std::min(static_cast<int>(s * nodes_per_length_), nb - 1);
    const int lo = std::clamp(k - 2, 0, nb - 5);
    const int in = (arc[lo + 1] <= s) + (arc[lo + 2] <= s) + (arc[lo + 3] <= s) + (arc[lo + 4] <= s);
    if (arc[lo] <= s && s < arc[lo + 5]) return lo + in;
  }
  return edge_search(s);
}

template <class Visit>
void Boundary::for_each_arc_weight(double s0, double s1, Visit&& visit) const {
  const int nb = n();
  const double p = perimeter();
  const double len = std::min(s1 - s0, p);
  int k = edge_at(s0);
  double base = std::floor(s0 / p) * p;  // unwrapped arc position of boundary node 0 for this lap
  if (s0 - base < arc_[k]) base -= p;    // guards fmod/floor round-off at the lap boundary
  if (len <= 1e-12 * p) {
    // Point force: linear interpolation between the edge's two nodes (consistent nodal force).
    const double h = arc_[k + 1] - arc_[k];
    const double xi = clamp01((s0 - base - arc_[k]) / h);
    visit(k, 1.0 - xi);
    visit((k + 1) % nb, xi);
    return;
  }
  // Uniform traction F/len over [s0, s0+len]: on each edge the consistent nodal forces are the
  // integrals of the two hat functions over the covered part, computed exactly.
  double pos = s0;
  const double end = s0 + len;
  while (pos < end) {
    const double e0 = base + arc_[k], h = arc_[k + 1] - arc_[k];
    const double a = std::max(pos, e0), b = std::min(end, e0 + h);
    if (b > a) {
      const double xa = (a - e0) / h, xb = (b - e0) / h;
      const double second = 0.5 * h * (xb * xb - xa * xa);
      const double first = h * (xb - xa) - second;
      visit(k, first / len);
      visit((k + 1) % nb, second / len);
    }
    pos = e0 + h;
    if (++k == nb) k = 0, base += p;
  }
}

}  // namespace talus::fem
