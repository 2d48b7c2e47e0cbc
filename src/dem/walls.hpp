#pragma once
// Rigid walls (platens): lines whose solid side is behind the inward normal. A wall either moves with
// a prescribed normal velocity or is driven by a stress servo (docs/method.md).
#include "core/vec2.hpp"

namespace talus::dem {

enum class WallControl { kVelocity, kServo };

struct Wall {
  Vec2 point;         // a point on the wall line, m
  Vec2 normal{0, 1};  // unit normal pointing into the sample
  WallControl control = WallControl::kVelocity;
  double velocity = 0;       // normal speed, m/s; positive moves the wall into the sample
  double target_stress = 0;  // servo target, Pa (compression positive)
  double servo_alpha = 0.2;  // fraction of the stress gap the servo closes per step (0, 1]
  double max_speed = 0.1;    // servo speed cap, m/s
  double length = 1;         // loaded length the wall stress is measured over, m (set by the owner)
  // Results of the last step.
  Vec2 force;               // force of the particles on the wall, N
  double normal_force = 0;  // compressive normal force, N (force . -normal)
  int n_contacts = 0;
};

// Normal stress on a wall (Pa, compression positive) for out-of-plane thickness t (m).
inline double wall_stress(const Wall& w, double thickness) {
  return w.normal_force / (w.length * thickness);
}

// Servo velocity: a wall displacement dx changes the wall force by about kn * n_c * dx, so closing a
// fraction alpha of the stress gap in one step of length dt takes
//   v = alpha * (target - stress) * L * t / (kn * max(n_c, 1) * dt),
// capped at max_speed. Positive v moves into the sample (raises the stress).
double servo_velocity(const Wall& w, double thickness, double kn, double dt);

}  // namespace talus::dem
