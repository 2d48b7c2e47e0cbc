#pragma once
// TALUS_SIMD_CLONES: compile a hot loop three times, for AVX-512 (x86-64-v4), for AVX2 and for the x86-64
// baseline, and pick one at load time (GCC function multi-versioning). The clones round alike: the loops
// are element by element and the build turns off fused multiply-add contraction (-ffp-contract=off,
// cmake/TalusWarnings.cmake), so a run gives the same bits whichever clone the machine picks (checked:
// crush_box's result files from an AVX2-only build and from this one on an AVX-512 machine are byte for
// byte the same). Off under AddressSanitizer, whose instrumentation of the ifunc-resolved clones crashes
// (GCC 12), and on compilers or targets without target_clones.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define TALUS_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define TALUS_SIMD_CLONES
#endif
