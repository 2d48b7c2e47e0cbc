# The Python package talus (docs/python.md). The build tree holds a copy of it in build/python/talus/,
# refreshed by every build when a file changes, where the compiled talus._core is to be built beside it;
# `talus plot` finds it there (apps/talus/python_launcher.hpp). `cmake --install` puts it in
# PREFIX/lib/talus/python/.
# The report's viewer (talus/report_viewer.js) is part of the package: talus.report inlines it.
file(GLOB_RECURSE TALUS_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} talus/*.py talus/*.js)
foreach(f ${TALUS_PYTHON_FILES})
  configure_file(${f} ${PROJECT_BINARY_DIR}/python/${f} COPYONLY)
endforeach()
install(DIRECTORY talus DESTINATION lib/talus/python FILES_MATCHING PATTERN "*.py" PATTERN "*.js" PATTERN "__pycache__" EXCLUDE)

# talus._core, the compiled part (python/core/), built beside the copy: pybind11 (Debian's pybind11-dev)
# for Debian's /usr/bin/python3, named explicitly so that another python3 first on PATH (one without
# Debian's numpy and pandas) is never the one the module is built for. Without pybind11 the module is
# skipped and the rest builds; the package then reads and draws results only. Not in the sanitizer and
# fuzz trees (a sanitized module would need the sanitizer runtime preloaded into Python).
set(TALUS_PYTHON "/usr/bin/python3" CACHE FILEPATH "The Python interpreter talus._core is built for")
set(TALUS_BUILD_PYTHON_CORE OFF PARENT_SCOPE)
if(TALUS_SANITIZE OR TALUS_FUZZ)
  message(STATUS "talus._core: not built in a sanitizer or fuzz tree")
  return()
endif()
set(PYTHON_EXECUTABLE "${TALUS_PYTHON}")  # pybind11's FindPythonLibsNew
set(Python_EXECUTABLE "${TALUS_PYTHON}")  # FindPython, when pybind11 is told to use it
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "talus._core: pybind11 not found (Debian's pybind11-dev, `make deps`): the Python package "
                 "is built without it (reading results only)")
  return()
endif()
message(STATUS "talus._core: pybind11 ${pybind11_VERSION} for ${PYTHON_EXECUTABLE}")
file(GLOB TALUS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
pybind11_add_module(_core NO_EXTRAS ${TALUS_CORE_SOURCES})  # no LTO: the binding is thin
# pybind11's and Python's headers come from imported targets, so they are system includes: their warnings
# do not reach -Werror; the module's own code keeps every warning of talus_options.
target_link_libraries(_core PRIVATE talus_options talus_runner)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/talus)
install(TARGETS _core LIBRARY DESTINATION lib/talus/python/talus)
set(TALUS_BUILD_PYTHON_CORE ON PARENT_SCOPE)
