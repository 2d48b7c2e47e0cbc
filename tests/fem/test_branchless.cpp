// fem/branchless.hpp: the branch-free forms give the plain forms' values bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/rng.hpp"
#include "fem/branchless.hpp"

using namespace talus;

namespace {

std::vector<double> probes() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> v{0.0,
                        -0.0,
                        1.0,
                        -1.0,
                        0.5,
                        std::nextafter(1.0, 2.0),
                        std::nextafter(0.0, -1.0),
                        4.9e-324,
                        -4.9e-324,
                        inf,
                        -inf,
                        std::numeric_limits<double>::quiet_NaN(),
                        1e300,
                        -1e300};
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) v.push_back(rng.uniform(-2.0, 3.0));
  return v;
}

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

}  // namespace

TEST(Branchless, Clamp01IsStdClampBitForBit) {
  for (double v : probes()) EXPECT_EQ(bits(fem::clamp01(v)), bits(std::clamp(v, 0.0, 1.0))) << v;
}

TEST(Branchless, KeepSmallestIsTheIfBitForBit) {
  // Sequences of offers (keys with repeats, NaN, infinities, signed zeros), each against the plain loop.
  const std::vector<double> v = probes();
  for (std::size_t i = 0; i < v.size(); i += 7) {
    fem::KeepSmallest kept(v[i], -v[i]);
    double key = v[i], value = -v[i];
    for (std::size_t j = 0; j < 40; ++j) {
      const double d = v[(i * 31 + j * 17) % v.size()], x = v[(i + j) % v.size()];
      kept.offer(d, x);
      if (d < key) key = d, value = x;
      EXPECT_EQ(bits(kept.key()), bits(key)) << i << " " << j;
      EXPECT_EQ(bits(kept.value()), bits(value)) << i << " " << j;
    }
  }
}

TEST(Branchless, PickIsTheConditional) {
  const std::vector<double> v = probes();
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    for (bool c : {false, true})
      EXPECT_EQ(bits(fem::pick(c, v[i], v[i + 1])), bits(c ? v[i] : v[i + 1])) << i;
}
