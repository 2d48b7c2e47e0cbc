# The breakage screen: a proof that a body cannot break, cheaper than its analysis, in front of it
# (docs/screen.md); patch hints and the memory prefetches of a screened check.
add_library(talus_screen STATIC screen.cpp bounds.cpp statics.cpp contacts.cpp patch_hint.cpp)
target_link_libraries(talus_screen PUBLIC talus_breakage talus_fem)
# As talus_fem and talus_breakage: errno and floating-point exception flags are never read, so sqrt is one
# instruction and the branch-free loops vectorise. Results are unchanged.
target_compile_options(talus_screen PRIVATE -fno-math-errno -fno-trapping-math)
