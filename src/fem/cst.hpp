#pragma once
// Constant-strain triangle (CST): geometry, constitutive matrix, strain-displacement matrix B (3x6) and
// the local stiffness K_e = t A B^T D B (6x6). Strain vector (exx, eyy, gxy), stress (sxx, syy, sxy) with
// tension positive (the internal convention); element DOFs (u0, v0, u1, v1, u2, v2).
#include <array>

#include "core/vec2.hpp"

namespace talus::fem {

enum class Plane { kStrain, kStress };

struct Elastic {
  double youngs = 7e10;   // E, Pa
  double poisson = 0.17;  // nu
  Plane plane = Plane::kStrain;
  double thickness = 0.01;  // t, m
};

using Mat3 = std::array<std::array<double, 3>, 3>;
using Mat36 = std::array<std::array<double, 6>, 3>;
using Mat6 = std::array<std::array<double, 6>, 6>;

// Isotropic D: plane stress E/(1-nu^2) [[1,nu,0],[nu,1,0],[0,0,(1-nu)/2]]; plane strain the same with
// E -> E/(1-nu^2) and nu -> nu/(1-nu), i.e. E/((1+nu)(1-2nu)) [[1-nu,nu,0],[nu,1-nu,0],[0,0,(1-2nu)/2]].
inline Mat3 constitutive(const Elastic& m) {
  double e = m.youngs;
  double nu = m.poisson;
  if (m.plane == Plane::kStrain) {
    e = e / (1.0 - nu * nu);
    nu = nu / (1.0 - nu);
  }
  const double c = e / (1.0 - nu * nu);
  return {{{c, c * nu, 0.0}, {c * nu, c, 0.0}, {0.0, 0.0, c * 0.5 * (1.0 - nu)}}};
}

struct CstGeometry {
  double area = 0.0;             // m^2 (positive for counter-clockwise nodes)
  std::array<double, 3> dndx{};  // shape function gradients, 1/m
  std::array<double, 3> dndy{};
};

inline CstGeometry cst_geometry(Vec2 p0, Vec2 p1, Vec2 p2) {
  CstGeometry g;
  const double twice = cross(p1 - p0, p2 - p0);
  g.area = 0.5 * twice;
  const std::array<Vec2, 3> p{p0, p1, p2};
  for (int i = 0; i < 3; ++i) {
    const Vec2 pj = p[(i + 1) % 3];
    const Vec2 pk = p[(i + 2) % 3];
    // N_i = (a_i + b_i x + c_i y) / (2A), b_i = y_j - y_k, c_i = x_k - x_j.
    g.dndx[i] = (pj.y - pk.y) / twice;
    g.dndy[i] = (pk.x - pj.x) / twice;
  }
  return g;
}

inline Mat36 strain_displacement(const CstGeometry& g) {
  Mat36 b{};
  for (int i = 0; i < 3; ++i) {
    b[0][2 * i] = g.dndx[i];
    b[1][2 * i + 1] = g.dndy[i];
    b[2][2 * i] = g.dndy[i];
    b[2][2 * i + 1] = g.dndx[i];
  }
  return b;
}

// D B: element stress per element nodal displacement (Pa/m).
inline Mat36 stress_displacement(const Mat3& d, const Mat36& b) {
  Mat36 db{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 6; ++c)
      for (int k = 0; k < 3; ++k) db[r][c] += d[r][k] * b[k][c];
  return db;
}

// K_e = t A B^T (D B), N/m.
inline Mat6 local_stiffness(const CstGeometry& g, const Mat3& d, double thickness) {
  const Mat36 b = strain_displacement(g);
  const Mat36 db = stress_displacement(d, b);
  Mat6 k{};
  const double ta = thickness * g.area;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) {
      double s = 0.0;
      for (int q = 0; q < 3; ++q) s += b[q][r] * db[q][c];
      k[r][c] = ta * s;
    }
  return k;
}

}  // namespace talus::fem
