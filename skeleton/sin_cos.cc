// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "skeleton/sin_cos.h"

#include <cmath>

#if defined(IKOPT_HAVE_SLEEF) && defined(__SSE2__)
#include <emmintrin.h>
#include <sleef.h>
#define IKOPT_SLEEF_SSE2 1
#endif

namespace ikopt {
namespace {

[[maybe_unused]] inline void SinCosOne(double x, double* s, double* c) {
#if defined(__GLIBC__)
  ::sincos(x, s, c);  // one call for both (glibc)
#else
  *s = std::sin(x);
  *c = std::cos(x);
#endif
}

}  // namespace

void SinCosMany(const double* x, double* s, double* c, int n) {
  int i = 0;
#if defined(IKOPT_SLEEF_SSE2)
  for (; i + 2 <= n; i += 2) {
    const Sleef___m128d_2 sc = Sleef_cinz_sincosd2_u35sse2(_mm_loadu_pd(x + i));
    _mm_storeu_pd(s + i, sc.x);
    _mm_storeu_pd(c + i, sc.y);
  }
  if (i < n) {  // the last of an odd count in a pair with 0: every angle takes the same function
    const Sleef___m128d_2 sc = Sleef_cinz_sincosd2_u35sse2(_mm_set_pd(0.0, x[i]));
    s[i] = _mm_cvtsd_f64(sc.x);
    c[i] = _mm_cvtsd_f64(sc.y);
  }
#else
  for (; i < n; ++i) SinCosOne(x[i], s + i, c + i);
#endif
}

}  // namespace ikopt
