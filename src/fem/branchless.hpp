#pragma once
// Branch-free forms of small decisions that the patch placement takes for every corner and every
// contact, where which way they go changes from call to call (a mispredicted branch costs ~15 cycles,
// a corner's whole distance ~10). Each gives bit for bit the value of the plain C++ it replaces, NaN and
// signed zeros included, so results do not change.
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

// if (d < best) { best = d; value = v; } (false when either is NaN).
inline void keep_if_less(double d, double v, double& best, double& value) {
#if defined(__SSE2__)
  const __m128d dd = _mm_set_sd(d), bb = _mm_set_sd(best);
  const __m128d less = _mm_cmplt_sd(dd, bb);  // all ones when d < best, ordered
  best = _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(less, dd), _mm_andnot_pd(less, bb)));
  const __m128d vv = _mm_set_sd(v), kept = _mm_set_sd(value);
  value = _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(less, vv), _mm_andnot_pd(less, kept)));
#else
  if (d < best) best = d, value = v;
#endif
}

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
