add_library(talus_analysis STATIC measure.cpp grading.cpp breakage_factors.cpp rothenburg.cpp sample.cpp repeat_statistics.cpp particle_motion.cpp)
target_link_libraries(talus_analysis PUBLIC talus_dem)
