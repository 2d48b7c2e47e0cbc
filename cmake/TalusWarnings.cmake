# Warning, floating-point and sanitizer flags shared by every Talus target (applied through talus_options).
add_library(talus_options INTERFACE)
target_compile_options(talus_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # -Wno-restrict: GCC 12 false positives on std::string concatenation at -O3 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
# Floating point: no fused multiply-add contraction. Results must not depend on which SIMD clone runs
# (src/fem/simd.hpp: an AVX-512 clone has FMA, the AVX2 and baseline clones do not), i.e. on the machine;
# with contraction on, the AVX-512 clone rounds differently and a run's breakage events diverge.
target_compile_options(talus_options INTERFACE -ffp-contract=off)
# Position-independent code (CMAKE_POSITION_INDEPENDENT_CODE) lets GCC assume by default that a global
# function may be replaced at load time, and so not inline it into its callers; nothing in Talus is
# replaced that way, so it may inline as it does without -fPIC.
target_compile_options(talus_options INTERFACE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
if(TALUS_WERROR)
  target_compile_options(talus_options INTERFACE -Werror)
endif()
if(TALUS_SANITIZE)
  # -Wno-maybe-uninitialized: with the sanitizers' instrumentation GCC 12 reports false positives inside
  # libstdc++ (std::regex's std::function members); the release tree keeps the warning as an error.
  target_compile_options(talus_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined
                                                 $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(talus_options INTERFACE -fsanitize=address,undefined)
endif()
if(TALUS_FUZZ)
  # libFuzzer's coverage feedback in every Talus library; the fuzz targets link with -fsanitize=fuzzer.
  target_compile_options(talus_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
# Debug-only internal invariants (TALUS_ASSERT) are on unless NDEBUG.
