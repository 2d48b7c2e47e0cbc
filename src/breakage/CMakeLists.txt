# Breakage analysis of one body: Hoek-Brown safety, line fits, the decision; analyse() for the DEM.
add_library(talus_breakage STATIC hoek_brown.cpp line_fit.cpp analyse.cpp decide.cpp)
target_link_libraries(talus_breakage PUBLIC talus_fem)
