add_library(talus_dem STATIC particles.cpp contact.cpp walls.cpp broad_phase.cpp world.cpp contact_view.cpp generation.cpp
                             health.cpp membrane.cpp membrane_contact.cpp)
target_link_libraries(talus_dem PUBLIC talus_geometry OpenMP::OpenMP_CXX fmt::fmt)
