#pragma once
// TALUS_ASSERT: internal invariants, checked in debug and sanitizer builds, free in release builds.
// User input is never checked with it: the io layer validates input always and reports a clear error.
#include <cstdio>
#include <cstdlib>

#ifndef NDEBUG
#define TALUS_ASSERT(cond)                                                                             \
  do {                                                                                                 \
    if (!(cond)) {                                                                                     \
      std::fprintf(stderr, "talus: internal error: %s:%d: assertion failed: %s\n", __FILE__, __LINE__, \
                   #cond);                                                                             \
      std::abort();                                                                                    \
    }                                                                                                  \
  } while (false)
#else
#define TALUS_ASSERT(cond) \
  do {                     \
  } while (false)
#endif
