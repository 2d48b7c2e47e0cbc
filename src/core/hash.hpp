#pragma once
// FNV-1a over raw bytes: the state hash of the determinism tests (bit-identical means hash-identical).
#include <bit>
#include <cstdint>
#include <span>

namespace talus {

class StateHash {
 public:
  void add(double v) { add_u64(std::bit_cast<std::uint64_t>(v)); }
  void add(std::int64_t v) { add_u64(static_cast<std::uint64_t>(v)); }
  void add(std::span<const double> vs) {
    for (double v : vs) add(v);
  }
  void add_u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h_ ^= (v >> (8 * i)) & 0xffU;
      h_ *= 0x100000001b3ULL;
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace talus
