add_library(talus_analysis STATIC measure.cpp)
target_link_libraries(talus_analysis PUBLIC talus_dem)
