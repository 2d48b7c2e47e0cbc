# Per-particle finite element model: CGAL mesher, CST kernel, the boundary and its patches, the influence
# data, the cached BodyModel.
# The mesher is its own library because CGAL's usage requirements (-frounding-math) would otherwise slow
# down the solver's floating-point code.
find_package(CGAL REQUIRED)
add_library(talus_fem_mesh STATIC mesh.cpp)
target_link_libraries(talus_fem_mesh PUBLIC talus_geometry PRIVATE CGAL::CGAL)
add_library(talus_fem STATIC body_model.cpp body_model_solve.cpp pinned_route.cpp boundary.cpp recovery.cpp
                             influence.cpp relieved_stresses.cpp)
target_link_libraries(talus_fem PUBLIC talus_fem_mesh talus_geometry Eigen3::Eigen)
# errno and floating-point exception flags are never read: without them sqrt is one instruction and the
# branch-free element loops (which divide before selecting) vectorise. Results are unchanged.
target_compile_options(talus_fem PRIVATE -fno-math-errno -fno-trapping-math)
