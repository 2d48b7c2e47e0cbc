# Per-particle finite element model: CGAL mesher, CST kernel, cached BodyModel.
# The mesher is its own library because CGAL's usage requirements (-frounding-math) would otherwise slow
# down the solver's floating-point code.
find_package(CGAL REQUIRED)
add_library(talus_fem_mesh STATIC mesh.cpp)
target_link_libraries(talus_fem_mesh PUBLIC talus_geometry PRIVATE CGAL::CGAL)
add_library(talus_fem STATIC body_model.cpp body_model_solve.cpp)
target_link_libraries(talus_fem PUBLIC talus_fem_mesh talus_geometry Eigen3::Eigen)
