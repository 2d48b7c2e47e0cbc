add_library(talus_geometry STATIC polygon.cpp intersection.cpp separation.cpp split.cpp splittable.cpp hull.cpp
                                  segment_overlap.cpp)
target_link_libraries(talus_geometry PUBLIC talus_core)
