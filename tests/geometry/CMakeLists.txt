talus_add_test(test_geometry SOURCES test_polygon.cpp LIBS talus_geometry)
