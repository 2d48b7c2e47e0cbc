#pragma once
// The one way the talus program runs Python (`talus plot`, the figures of `talus calibrate`): Debian's
// /usr/bin/python3 (or $TALUS_PYTHON) with `-m MODULE`, the folder holding the `talus` package put first
// on PYTHONPATH, started directly (fork + exec, no shell), so no path or argument needs quoting.
#include <filesystem>
#include <string>
#include <vector>

namespace talus::app {

// The folder that holds the package (its talus/__init__.py), the first of (docs/python.md):
//   $TALUS_PYTHON_DIR;
//   BIN/../python            the build tree's copy of the package (build/bin/talus -> build/python);
//   BIN/../lib/talus/python  an installed talus (`cmake --install`: PREFIX/bin/talus);
//   the python/ folder of the source tree the program was built from.
// BIN is the folder of the running executable. Empty when none holds the package.
std::filesystem::path python_package_dir();

// Runs `PYTHON -m module args...` and returns its exit status; 127 when it cannot be started (a line on
// stderr says why), 128 + N when signal N ended it.
int run_python_module(const std::string& module, const std::vector<std::string>& args);

}  // namespace talus::app
