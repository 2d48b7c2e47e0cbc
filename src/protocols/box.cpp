#include "protocols/box.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace talus::protocols {

std::vector<dem::Wall> make_box_walls(double x0, double x1, double y0, double y1) {
  std::vector<dem::Wall> w(4);
  w[kLeft].point = {x0, y0};
  w[kLeft].normal = {1.0, 0.0};
  w[kRight].point = {x1, y0};
  w[kRight].normal = {-1.0, 0.0};
  w[kBottom].point = {x0, y0};
  w[kBottom].normal = {0.0, 1.0};
  w[kTop].point = {x0, y1};
  w[kTop].normal = {0.0, -1.0};
  update_box_lengths(w);
  return w;
}

double box_width(const std::vector<dem::Wall>& walls) {
  return walls[kRight].point.x - walls[kLeft].point.x;
}
double box_height(const std::vector<dem::Wall>& walls) {
  return walls[kTop].point.y - walls[kBottom].point.y;
}

void update_box_lengths(std::vector<dem::Wall>& walls) {
  const double w = box_width(walls);
  const double h = box_height(walls);
  walls[kLeft].length = walls[kRight].length = h;
  walls[kBottom].length = walls[kTop].length = w;
}

bool compact_box(dem::World& w, const Compaction& c, CompactionState& st,
                 const std::function<bool()>& after_step, const std::function<void()>& step) {
  auto& walls = w.walls();
  const double t = w.params().thickness;
  if (!st.started) {
    for (auto& wall : walls) {
      wall.control = dem::WallControl::kVelocity;
      wall.velocity = c.wall_speed;
      wall.target_stress = c.target_stress;
      wall.max_speed = c.servo_max_speed;
    }
    // The switch to servo control looks at wall stresses smoothed over about 500 steps: single
    // collisions of a loose sample with a fast wall give stress spikes that say nothing about the packing.
    st.smooth.assign(walls.size(), 0.0);
    st.started = true;
  }
  const double keep = 1.0 - 1.0 / 500.0;
  while (st.steps < c.max_steps) {
    if (st.servo) {
      double worst = 0.0;
      for (const auto& wall : walls)
        worst = std::max(worst, std::abs(dem::wall_stress(wall, t) / c.target_stress - 1.0));
      if (worst <= c.tolerance && w.stats().unbalanced_force_ratio <= c.max_unbalanced) {
        st.converged = true;
        return true;
      }
    }
    if (step) {
      step();
    } else {
      w.step();
    }
    ++st.steps;
    update_box_lengths(walls);
    double lo = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < walls.size(); ++k) {
      st.smooth[k] = keep * st.smooth[k] + (1.0 - keep) * dem::wall_stress(walls[k], t);
      lo = std::min(lo, st.smooth[k]);
    }
    if (!st.servo && lo >= c.servo_from * c.target_stress) {
      st.servo = true;
      for (auto& wall : walls) wall.control = dem::WallControl::kServo;
    }
    if (after_step && !after_step()) return false;
  }
  return true;
}

std::int64_t compact_box(dem::World& w, const Compaction& c, const std::function<bool()>& after_step) {
  CompactionState st;
  return compact_box(w, c, st, after_step) ? st.steps : -1;
}

dem::Particles particles_from_sample(const dem::Sample& s, double density, double thickness) {
  dem::Particles p;
  for (std::size_t k = 0; k < s.shapes.size(); ++k) {
    dem::NewParticle np;
    np.shape_world = s.shapes[k];
    np.id = static_cast<std::int64_t>(k);
    dem::append_particle(p, np, density, thickness);
  }
  return p;
}

}  // namespace talus::protocols
