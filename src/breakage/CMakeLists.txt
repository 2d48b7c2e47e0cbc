# Breakage analysis of one body (docs/fem.md): Hoek-Brown safety, the decision, line fits; analyse().
add_library(talus_breakage STATIC hoek_brown.cpp line_fit.cpp patch_arc.cpp analyse.cpp decide.cpp)
target_link_libraries(talus_breakage PUBLIC talus_fem)
# errno and floating-point exception flags are never read: without them sqrt is one instruction and the
# branch-free element loops (which divide before selecting) vectorise. Results are unchanged.
target_compile_options(talus_breakage PRIVATE -fno-math-errno -fno-trapping-math)
