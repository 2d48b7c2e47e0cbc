// talus._core.run_case and run_fea: `talus run` and `talus fea` in-process, through the runner the program
// calls (apps/talus/run_files.hpp). The GIL is released while the case runs; the progress hook takes it
// back to call the Python callback and to look for a pending Ctrl-C, and either stops the run (it ends
// interrupted, with its checkpoint) and is raised once the run has returned.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "core/error.hpp"
#include "run_files.hpp"

namespace py = pybind11;

namespace talus::python {
namespace {

// What the hooks share with the call that runs the case.
struct PythonProgress {
  py::object callback;            // None or callable(stage, step, strain, n_particles, n_breaks)
  std::exception_ptr error;       // the exception that stopped the run (the callback's, or KeyboardInterrupt)
  std::atomic<bool> stop{false};  // polled every step without the GIL
};

app::RunHooks python_hooks(PythonProgress& p) {
  app::RunHooks hooks;
  hooks.quiet = true;  // Python reports progress through the callback
  hooks.on_progress = [&p](const app::ProgressReport& r) {
    if (p.stop) return;
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!p.callback.is_none())
        p.callback(std::string(r.stage), r.step, r.axial_strain, r.n_particles, r.n_breaks);
    } catch (...) {
      p.error = std::current_exception();
      p.stop = true;
    }
  };
  hooks.stop_requested = [&p] { return p.stop.load(); };
  return hooks;
}

// Returns the result folder and the exit status of `talus run` (0 completed, 1 interrupted); raises
// talus.InputError for bad input, talus.RunError for a failed run, and the callback's exception or
// KeyboardInterrupt for a run it stopped.
std::pair<std::string, int> run_case(const std::string& case_file, const std::string& case_text,
                                     const std::string& case_name, const std::vector<std::string>& overrides,
                                     const std::string& out, int threads, bool force, py::object progress) {
  app::CaseRequest request{case_file, case_text, case_name, out, threads, overrides, force};
  PythonProgress p;
  p.callback = std::move(progress);
  app::CaseEnd end;
  {
    py::gil_scoped_release released;
    end = app::run_case_request(request, python_hooks(p));
  }
  if (p.error) std::rethrow_exception(p.error);
  if (!end.error.empty()) throw RunError(end.error);
  return {app::output_folder(out, case_file).string(), end.exit_status};
}

// Returns the result folder.
std::string run_fea(const std::string& spec_file, const std::string& out, bool force) {
  const std::filesystem::path folder = app::output_folder(out, spec_file);
  py::gil_scoped_release released;
  app::run_fea_into(spec_file, folder, force);
  return folder.string();
}

}  // namespace

void add_running(py::module_& m) {
  m.def("run_case", &run_case, py::arg("case_file"), py::arg("case_text"), py::arg("case_name"),
        py::arg("overrides"), py::arg("out"), py::arg("threads"), py::arg("force"), py::arg("progress"),
        "Runs a case as `talus run` does (talus.run is the documented interface).");
  m.def("run_fea", &run_fea, py::arg("spec_file"), py::arg("out"), py::arg("force"),
        "Analyses an FE spec as `talus fea` does (talus.fea is the documented interface).");
}

}  // namespace talus::python
