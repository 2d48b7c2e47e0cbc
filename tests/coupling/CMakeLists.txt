# The DEM-FE coupling on small assemblies: a squeezed particle splits along its loading axis, the screen
# changes no decision, unsplittable particles are skipped without changing a result.
talus_add_test(test_crusher SOURCES test_crusher.cpp LIBS talus_coupling talus_protocols talus_analysis)
