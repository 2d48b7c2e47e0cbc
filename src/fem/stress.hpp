#pragma once
// Stress at the interface: the FE works tension positive; everything user-facing (and the Hoek-Brown
// criterion) is compression positive with sigma1 >= sigma3 in plane (docs/method.md).
#include <cmath>

namespace talus::fem {

struct Principal {
  double sxx, syy, sxy;  // compression positive, Pa
  double sigma1;         // major principal stress (largest compression), Pa
  double sigma3;         // minor in-plane principal stress, Pa
  double theta1;         // direction of sigma1 from the x axis, rad, in (-pi/2, pi/2]
};

// From the internal tension-positive components (Pa).
inline Principal principal_compression_positive(double sxx_t, double syy_t, double sxy_t) {
  Principal p{-sxx_t, -syy_t, -sxy_t, 0.0, 0.0, 0.0};
  const double mean = 0.5 * (p.sxx + p.syy);
  const double half = 0.5 * (p.sxx - p.syy);
  const double r = std::hypot(half, p.sxy);
  p.sigma1 = mean + r;
  p.sigma3 = mean - r;
  p.theta1 = 0.5 * std::atan2(2.0 * p.sxy, p.sxx - p.syy);
  return p;
}

// sigma1 and sigma3 alone (compression positive, Pa) from the tension-positive components, the radius
// taken as sqrt(h^2 + t^2) rather than hypot: a library call per element would keep the element loops
// from vectorising, and the squares neither overflow nor underflow for the stresses of a rock. It can
// differ from principal_compression_positive() in the last bit.
struct PrincipalPair {
  double sigma1, sigma3;
};
inline PrincipalPair principal_pair(double sxx_t, double syy_t, double sxy_t) {
  const double mean = -0.5 * (sxx_t + syy_t);
  const double half = -0.5 * (sxx_t - syy_t);
  const double r = std::sqrt(half * half + sxy_t * sxy_t);
  return {mean + r, mean - r};
}

}  // namespace talus::fem
