# The DEM-FE coupling: every loaded particle of a DEM world checked by its own FE model, and the ones that
# break split (coupling/crusher.hpp: gather, model, evaluate, cut, apply).
add_library(talus_coupling STATIC body_loads.cpp crusher.cpp)
target_link_libraries(talus_coupling PUBLIC talus_dem talus_breakage talus_screen)
