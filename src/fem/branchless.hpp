#pragma once
// Branch-free forms of small decisions that the patch placement takes for every corner and every
// contact, where which way they go changes from call to call, so that a branch on them is often
// mispredicted.
// Each gives bit for bit the value of the plain C++ it replaces, NaN and signed zeros included, so
// results do not change.
#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace talus::fem {

// std::clamp(v, 0.0, 1.0). MAXSD a, b is (a > b ? a : b) and MINSD a, b is (a < b ? a : b), so with the
// constant first they are std::max(v, 0.0) = (v < 0 ? 0 : v) and std::min(x, 1.0) = (1 < x ? 1 : x),
// which together are std::clamp's (v < 0 ? 0 : 1 < v ? 1 : v) for every v.
inline double clamp01(double v) {
#if defined(__SSE2__)
  const __m128d x = _mm_max_sd(_mm_set_sd(0.0), _mm_set_sd(v));
  return _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(1.0), x));
#else
  return std::min(std::max(v, 0.0), 1.0);
#endif
}

// The (key, value) pair of the smallest key offered: offer(d, v) does "if (d < key) { key = d; value = v;
// }" (false when either is NaN, so the first of equal keys stays). Both halves travel in one SSE
// register: one compare, its lane copied to both, one select.
class KeepSmallest {
 public:
  KeepSmallest(double key, double value) {
#if defined(__SSE2__)
    kv_ = _mm_set_pd(value, key);
#else
    key_ = key, value_ = value;
#endif
  }
  void offer(double key, double value) {
#if defined(__SSE2__)
    const __m128d c = _mm_set_pd(value, key);
    const __m128d less = _mm_cmplt_sd(c, kv_);         // lane 0: all ones when key < kept key
    const __m128d both = _mm_unpacklo_pd(less, less);  // that lane in both
    kv_ = _mm_or_pd(_mm_and_pd(both, c), _mm_andnot_pd(both, kv_));
#else
    if (key < key_) key_ = key, value_ = value;
#endif
  }
  double key() const {
#if defined(__SSE2__)
    return _mm_cvtsd_f64(kv_);
#else
    return key_;
#endif
  }
  double value() const {
#if defined(__SSE2__)
    return _mm_cvtsd_f64(_mm_unpackhi_pd(kv_, kv_));
#else
    return value_;
#endif
  }

 private:
#if defined(__SSE2__)
  __m128d kv_;  // lane 0 the key, lane 1 the value
#else
  double key_, value_;
#endif
};

// c ? a : b.
inline double pick(bool c, double a, double b) {
#if defined(__SSE2__)
  const __m128d mask = _mm_castsi128_pd(_mm_set1_epi64x(-static_cast<long long>(c)));
  return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(mask, _mm_set_sd(a)), _mm_andnot_pd(mask, _mm_set_sd(b))));
#else
  return c ? a : b;
#endif
}

}  // namespace talus::fem
