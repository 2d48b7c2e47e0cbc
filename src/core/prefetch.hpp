#pragma once
// prefetch_range: a hint, with no effect on any result, that the bytes [p, p + bytes) will be read soon.
// The FE check of a model that is in main memory reads scattered pieces of it; asking for all their cache
// lines first lets the misses overlap instead of following one another.
#include <cstddef>
#include <cstdint>

namespace talus {

inline constexpr std::size_t kCacheLine = 64;  // bytes, x86-64

inline void prefetch_range(const void* p, std::size_t bytes) {
  if (bytes == 0) return;
  const auto first = reinterpret_cast<std::uintptr_t>(p) & ~(kCacheLine - 1);
  const auto last = reinterpret_cast<std::uintptr_t>(p) + bytes - 1;
  for (std::uintptr_t a = first; a <= last; a += kCacheLine)
    __builtin_prefetch(reinterpret_cast<const void*>(a));
}

}  // namespace talus
