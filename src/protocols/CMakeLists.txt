add_library(talus_protocols STATIC box.cpp run.cpp biaxial.cpp membrane_boundary.cpp failure_cause.cpp scripted.cpp)
target_link_libraries(talus_protocols PUBLIC talus_dem talus_coupling talus_analysis)
