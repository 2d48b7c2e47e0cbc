talus_add_test(test_geometry SOURCES test_polygon.cpp test_splittable.cpp LIBS talus_geometry)

# Boost.Geometry is the independent reference for the overlap and split kernels; it is header-only and
# used by tests alone. Its imported target is a system include, so our warning flags skip its headers.
find_package(Boost 1.74 REQUIRED)
talus_add_test(test_geometry_reference SOURCES test_reference.cpp test_reference_split.cpp test_separation.cpp
               test_segment_overlap.cpp LIBS talus_geometry Boost::headers LABEL unit)
# Boost 1.74 rescales overlay inputs to an integer grid by default, which costs it ~1e-7 relative accuracy:
# far too coarse for a reference. NO_ROBUSTNESS makes it intersect in plain doubles.
target_compile_definitions(test_geometry_reference PRIVATE BOOST_GEOMETRY_NO_ROBUSTNESS
                                                           BOOST_ALLOW_DEPRECATED_HEADERS)
# The convex hull against its defining properties and Boost.Geometry's hull (same Boost settings as above).
talus_add_test(test_hull SOURCES test_hull.cpp LIBS talus_geometry Boost::headers LABEL unit)
target_compile_definitions(test_hull PRIVATE BOOST_GEOMETRY_NO_ROBUSTNESS BOOST_ALLOW_DEPRECATED_HEADERS)
