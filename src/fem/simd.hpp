#pragma once
// TALUS_SIMD_CLONES: compile a hot loop twice, for AVX2 (+FMA) and for the x86-64 baseline, and pick one at
// load time (GCC function multi-versioning). Off under AddressSanitizer, whose instrumentation of the
// ifunc-resolved clones crashes (GCC 12), and on compilers or targets without target_clones.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define TALUS_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define TALUS_SIMD_CLONES
#endif
