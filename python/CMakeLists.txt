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
