// talus._core.Simulation: a test scripted step by step (protocols/scripted.hpp) with its state as numpy
// arrays. Every array is a new copy of the state at the time of the call (the particle arrays change
// length and order as particles break, so a view would not stay valid); the walls are set through
// their plain fields, as the protocols set them.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "core/error.hpp"
#include "dem/walls.hpp"
#include "io/case_config.hpp"
#include "protocols/scripted.hpp"

namespace py = pybind11;

namespace talus::python {
namespace {

using protocols::ScriptedTest;

protocols::Case load(const std::string& case_file, const std::string& case_text,
                     const std::vector<std::string>& overrides) {
  return case_file.empty() ? io::load_case_text(case_text, "config", overrides).value
                           : io::load_case(case_file, overrides).value;
}

// An (n, 2) array of the x and y of `v`.
py::array_t<double> xy(const std::vector<Vec2>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < v.size(); ++k) {
    m(static_cast<py::ssize_t>(k), 0) = v[k].x;
    m(static_cast<py::ssize_t>(k), 1) = v[k].y;
  }
  return a;
}

template <class T, class F>
py::array_t<T> column(std::size_t n, F&& f) {
  py::array_t<T> a(static_cast<py::ssize_t>(n));
  auto m = a.template mutable_unchecked<1>();
  for (std::size_t k = 0; k < n; ++k) m(static_cast<py::ssize_t>(k)) = f(k);
  return a;
}

dem::Wall& wall(ScriptedTest& s, int k) {
  if (k < 0 || k >= static_cast<int>(s.world().walls().size()))
    throw py::index_error("wall index out of range");
  return s.world().walls()[static_cast<std::size_t>(k)];
}

// n steps with the GIL released, in chunks between which a pending Ctrl-C is raised.
void step(ScriptedTest& s, std::int64_t n) {
  constexpr std::int64_t kChunk = 2000;
  for (std::int64_t done = 0; done < n;) {
    const std::int64_t k = std::min(kChunk, n - done);
    {
      py::gil_scoped_release released;
      omp_set_num_threads(s.config().threads);
      s.step(k);
    }
    done += k;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
}

py::list breaks(const ScriptedTest& s) {
  py::list out;
  for (const coupling::BreakEvent& e : s.breaks()) {
    py::dict d;
    d["step"] = e.step;
    d["axial_strain"] = e.axial_strain;
    d["parent_id"] = e.parent_id;
    d["child_a_id"] = e.child_a_id;
    d["child_b_id"] = e.child_b_id;
    d["generation"] = e.generation;
    d["first_mode"] = breakage::to_string(e.first_mode);
    d["area_parent_m2"] = e.area_parent;
    out.append(d);
  }
  return out;
}

void add_state(py::class_<ScriptedTest>& c) {
  using P = const ScriptedTest&;
  c.def_property_readonly("positions", [](P s) { return xy(s.world().particles().position); });
  c.def_property_readonly("velocities", [](P s) { return xy(s.world().particles().velocity); });
  c.def_property_readonly("angles",
                          [](P s) { return py::array_t<double>(py::cast(s.world().particles().angle)); });
  c.def_property_readonly("angular_velocities",
                          [](P s) { return py::array_t<double>(py::cast(s.world().particles().omega)); });
  c.def_property_readonly("areas",
                          [](P s) { return py::array_t<double>(py::cast(s.world().particles().area)); });
  c.def_property_readonly("ids",
                          [](P s) { return py::array_t<std::int64_t>(py::cast(s.world().particles().id)); });
  c.def_property_readonly("generations",
                          [](P s) { return py::array_t<int>(py::cast(s.world().particles().generation)); });
  c.def_property_readonly("contact_ids", [](P s) {
    const auto& cs = s.world().contacts();
    py::array_t<std::int64_t> a({static_cast<py::ssize_t>(cs.size()), py::ssize_t{2}});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t k = 0; k < cs.size(); ++k) {
      m(static_cast<py::ssize_t>(k), 0) = cs[k].id_i;
      m(static_cast<py::ssize_t>(k), 1) = cs[k].id_j;
    }
    return a;
  });
  c.def_property_readonly("contact_normal_forces", [](P s) {
    const auto& cs = s.world().contacts();
    return column<double>(cs.size(), [&](std::size_t k) { return cs[k].fn; });
  });
  c.def_property_readonly("contact_forces", [](P s) {
    std::vector<Vec2> f;
    for (const dem::Contact& k : s.world().contacts()) f.push_back(k.force);
    return xy(f);
  });
}

void add_walls(py::class_<ScriptedTest>& c) {
  c.def(
      "wall_position",
      [](ScriptedTest& s, int k) {
        const Vec2 p = wall(s, k).point;
        return py::make_tuple(p.x, p.y);
      },
      py::arg("wall"));
  c.def(
      "wall_stress",
      [](ScriptedTest& s, int k) { return dem::wall_stress(wall(s, k), s.world().params().thickness); },
      py::arg("wall"));
  c.def(
      "set_wall_velocity",
      [](ScriptedTest& s, int k, double v) {
        dem::Wall& w = wall(s, k);
        w.control = dem::WallControl::kVelocity;
        w.velocity = v;
      },
      py::arg("wall"), py::arg("velocity"));
  c.def(
      "set_wall_servo",
      [](ScriptedTest& s, int k, double stress, double max_speed) {
        dem::Wall& w = wall(s, k);
        w.control = dem::WallControl::kServo;
        w.target_stress = stress;
        w.max_speed = max_speed;
      },
      py::arg("wall"), py::arg("stress"), py::arg("max_speed"));
}

}  // namespace

void add_simulation(py::module_& m) {
  py::class_<ScriptedTest> c(m, "Simulation",
                             "A test scripted step by step (talus.Simulation documents it).");
  c.def(py::init(
            [](const std::string& file, const std::string& text, const std::vector<std::string>& overrides) {
              return std::make_unique<ScriptedTest>(load(file, text, overrides));
            }),
        py::arg("case_file"), py::arg("case_text"), py::arg("overrides"));
  c.def("step", &step, py::arg("n"));
  c.def_property("breakage", &ScriptedTest::breakage_on, &ScriptedTest::set_breakage);
  c.def_property_readonly("step_count", [](const ScriptedTest& s) { return s.world().step_count(); });
  c.def_property_readonly("time", [](const ScriptedTest& s) { return s.world().time(); });
  c.def_property_readonly("dt", [](const ScriptedTest& s) { return s.world().dt(); });
  c.def_property_readonly("thickness", [](const ScriptedTest& s) { return s.world().params().thickness; });
  c.def_property_readonly("axial_strain", &ScriptedTest::axial_strain);
  c.def("reset_axial_strain", &ScriptedTest::reset_axial_strain);
  c.def_property_readonly("kinetic_energy",
                          [](const ScriptedTest& s) { return s.world().stats().kinetic_energy; });
  c.def_property_readonly("breaks", &breaks);
  c.def(
      "set_friction", [](ScriptedTest& s, double mu) { s.world().set_friction(mu); }, py::arg("friction"));
  add_state(c);
  add_walls(c);
}

}  // namespace talus::python
