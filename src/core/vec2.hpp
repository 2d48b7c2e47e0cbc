#pragma once
// A 2D vector of doubles: the value type every geometry kernel works on. Plain data, SI units (m).
#include <cmath>

namespace talus {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
constexpr Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
constexpr Vec2 operator-(Vec2 a) {
  return {-a.x, -a.y};
}
constexpr Vec2 operator*(double s, Vec2 a) {
  return {s * a.x, s * a.y};
}
constexpr Vec2 operator*(Vec2 a, double s) {
  return {s * a.x, s * a.y};
}
constexpr Vec2 operator/(Vec2 a, double s) {
  return {a.x / s, a.y / s};
}
constexpr Vec2& operator+=(Vec2& a, Vec2 b) {
  a.x += b.x;
  a.y += b.y;
  return a;
}
constexpr Vec2& operator-=(Vec2& a, Vec2 b) {
  a.x -= b.x;
  a.y -= b.y;
  return a;
}
constexpr Vec2& operator*=(Vec2& a, double s) {
  a.x *= s;
  a.y *= s;
  return a;
}
constexpr bool operator==(Vec2 a, Vec2 b) {
  return a.x == b.x && a.y == b.y;
}

constexpr double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
// z-component of the 3D cross product: positive when b is counter-clockwise from a.
constexpr double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
// Cross product of a scalar angular velocity (out of plane) with an in-plane vector: w x r.
constexpr Vec2 cross(double w, Vec2 r) {
  return {-w * r.y, w * r.x};
}
constexpr Vec2 perp(Vec2 a) {
  return {-a.y, a.x};
}  // a rotated by +90 degrees
constexpr double length_squared(Vec2 a) {
  return dot(a, a);
}
inline double length(Vec2 a) {
  return std::hypot(a.x, a.y);
}
inline Vec2 normalized(Vec2 a) {
  const double l = length(a);
  return l > 0.0 ? a / l : Vec2{};
}
// Rotation by angle c = cos(theta), s = sin(theta).
constexpr Vec2 rotate(Vec2 a, double c, double s) {
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

}  // namespace talus
