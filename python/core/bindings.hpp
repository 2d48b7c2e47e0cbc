#pragma once
// The parts of talus._core, each defined in its own file and added to the module by module.cpp.
#include <pybind11/pybind11.h>

namespace talus::python {

// run_case and run_fea (run_binding.cpp): the runner of `talus run` and `talus fea` called in-process.
void add_running(pybind11::module_& m);
// Simulation (simulation_binding.cpp): a test scripted step by step, its state as numpy arrays.
void add_simulation(pybind11::module_& m);

}  // namespace talus::python
