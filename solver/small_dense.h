// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Small dense kernels: Cholesky factorisation and triangular solves of symmetric positive
// definite systems of at most kSmallDense = 16 unknowns, and the LU factorisation of a
// q × (q + 1) matrix's transpose (its null vector and its two kinds of solve), on row-major
// stack arrays.
//
// Written out because Eigen, at sizes known only at run time, sends 7 × 7 factorisations,
// products and triangular solves through its general (blocked, GEMM / TRSM) code paths, which
// cost several times the arithmetic at these sizes (callgrind: the level refinement's step on
// Panda, 19 600 instructions with Eigen's LLT, LDLT and products; the lean LM's 7 × 7 LLT,
// ~1.6k instructions per iteration). Every inner loop is a dot product of two contiguous rows.
// Used by the lean LM (solver/lm_solver.cc) and the level refinement's arm path
// (solver/level_refinement.cc); nothing else of this kind exists in the libraries we use.
//
//   Cholesky(L, n):  A = L Lᵀ in place on the lower triangle of the leading n × n block; the
//                    diagonal is stored as 1 / L_ii so that the substitutions multiply (a
//                    division's latency sits on the dependency chain of every substitution).
//   ForwardSolve:    v ← L⁻¹ v;   BackSolve: v ← L⁻ᵀ v;   CholeskySolve: v ← (L Lᵀ)⁻¹ v.
//
// Thread-safety: pure functions of their arguments.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ikopt {
namespace small_dense {

constexpr int kSmallDense = 16;
using Square = double[kSmallDense][kSmallDense];

// Dot products of up to 8 terms are unrolled at compile time: the same sums in the same order
// (bit-identical answers), without the loop's counter and branch on every term, which at these
// lengths cost about as much as the arithmetic (callgrind, `ikopt bench --posture 1`, 300
// targets: Panda 302.2k -> 291.2k instructions a solve, iiwa14 209.1k -> 200.6k; without the
// posture 158.5k -> 151.8k and 99.4k -> 94.4k).
template <int N>
inline double DotN(const double* a, const double* b) {
  double s = 0.0;
  for (int k = 0; k < N; ++k) s += a[k] * b[k];
  return s;
}
inline double Dot(const double* a, const double* b, int n) {
  switch (n) {
    case 0: return 0.0;
    case 1: return DotN<1>(a, b);
    case 2: return DotN<2>(a, b);
    case 3: return DotN<3>(a, b);
    case 4: return DotN<4>(a, b);
    case 5: return DotN<5>(a, b);
    case 6: return DotN<6>(a, b);
    case 7: return DotN<7>(a, b);
    case 8: return DotN<8>(a, b);
    default: break;
  }
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += a[k] * b[k];
  return s;
}

// Complete unrolling of the loops of the fixed-size forms below, which GCC does not do on its
// own at -O3 for 7 × 7 (the dot products were then calls through Dot's switch: callgrind, the
// lean LM's 7 × 7 Cholesky, ~790 instructions).
// The factorisation and the substitutions take 12 (IKOPT_UNROLL_FACTOR: their fixed sizes go
// to 12), the dot products 8.
#if defined(__GNUC__) && !defined(__clang__)
#define IKOPT_UNROLL _Pragma("GCC unroll 8")
#define IKOPT_UNROLL_FACTOR _Pragma("GCC unroll 12")
#elif defined(__clang__)
#define IKOPT_UNROLL _Pragma("unroll")
#define IKOPT_UNROLL_FACTOR _Pragma("unroll")
#else
#define IKOPT_UNROLL
#define IKOPT_UNROLL_FACTOR
#endif

// Dot products in two interleaved partial sums, the even terms and the odd terms, added at
// the end (and an odd count's last term after them): one SSE2 multiply and add per pair of
// terms instead of one scalar multiply and add per term. The order of the sum differs from
// Dot's, so the last bits may; the plain C++ form below computes the same sums in the same
// order as the SSE2 form (the same bits on any target without fused multiply-adds). Used for
// the lean LM's gradient and normal matrix, where the columns have one entry per residual
// (callgrind, BM_SolveInto on Panda, per iteration: see solver/lm_solver.cc).
template <int N>
inline double Dot2N(const double* a, const double* b, int n_rt) {
  const int n = N > 0 ? N : n_rt;
  int k = 0;
#if defined(__SSE2__)
  __m128d s = _mm_setzero_pd();
  IKOPT_UNROLL
  for (; k + 2 <= n; k += 2) {
    s = _mm_add_pd(s, _mm_mul_pd(_mm_loadu_pd(a + k), _mm_loadu_pd(b + k)));
  }
  double r = _mm_cvtsd_f64(s) + _mm_cvtsd_f64(_mm_unpackhi_pd(s, s));
#else
  double s0 = 0.0, s1 = 0.0;
  for (; k + 2 <= n; k += 2) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
  }
  double r = s0 + s1;
#endif
  if (k < n) r += a[k] * b[k];
  return r;
}
inline double Dot2(const double* a, const double* b, int n) {
  switch (n) {
    case 0: return 0.0;
    case 1: return a[0] * b[0];
    case 2: return Dot2N<2>(a, b, 2);
    case 3: return Dot2N<3>(a, b, 3);
    case 4: return Dot2N<4>(a, b, 4);
    case 5: return Dot2N<5>(a, b, 5);
    case 6: return Dot2N<6>(a, b, 6);
    case 7: return Dot2N<7>(a, b, 7);
    case 8: return Dot2N<8>(a, b, 8);
    default: return Dot2N<0>(a, b, n);
  }
}

// The factorisation and the substitutions below are templates on the size: N > 0 fixes it at
// compile time (the loops are then unrolled, with the same operations in the same order as
// the run-time form, N = 0), and the entry points dispatch n ≤ 12 to those forms. Sizes 9–12
// (an arm on a torso or a floating base: the Atlas arm's 10 free variables) were added on
// 2026-12-25: its run-time 10 × 10 factorisation took ~1.2k instructions, and with the fixed
// forms a solve takes 7.7 % fewer (callgrind, `ikopt bench`, 300 targets; the same answers).
// Dot's switch stays at 8 terms: to 11 it cost Panda, iiwa14 and UR5e 0.4–1.3 % (their 7 × 7
// factorisation calls Dot out of line).
template <int N>
inline bool CholeskyN(Square& L, int n_rt, double* dmin, double* dmax) {
  const int n = N > 0 ? N : n_rt;
  *dmin = std::numeric_limits<double>::infinity();
  *dmax = 0.0;
  IKOPT_UNROLL_FACTOR
  for (int j = 0; j < n; ++j) {
    const double d = L[j][j] - Dot(L[j], L[j], j);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    *dmin = std::min(*dmin, d);
    *dmax = std::max(*dmax, d);
    const double inv = 1.0 / std::sqrt(d);
    L[j][j] = inv;
    IKOPT_UNROLL_FACTOR
    for (int i = j + 1; i < n; ++i) L[i][j] = (L[i][j] - Dot(L[i], L[j], j)) * inv;
  }
  return true;
}
template <int N>
inline void ForwardSolveN(const Square& L, int n_rt, double* v) {
  const int n = N > 0 ? N : n_rt;
  IKOPT_UNROLL_FACTOR
  for (int i = 0; i < n; ++i) v[i] = (v[i] - Dot(L[i], v, i)) * L[i][i];
}
template <int N>
inline void BackSolveN(const Square& L, int n_rt, double* v) {
  const int n = N > 0 ? N : n_rt;
  IKOPT_UNROLL_FACTOR
  for (int i = n - 1; i >= 0; --i) {
    double x = v[i];
    IKOPT_UNROLL_FACTOR
    for (int k = i + 1; k < n; ++k) x -= L[k][i] * v[k];
    v[i] = x * L[i][i];
  }
}

#define IKOPT_SMALL_DENSE_DISPATCH(F, ...) \
  switch (n) {                             \
    case 1: return F<1>(__VA_ARGS__);      \
    case 2: return F<2>(__VA_ARGS__);      \
    case 3: return F<3>(__VA_ARGS__);      \
    case 4: return F<4>(__VA_ARGS__);      \
    case 5: return F<5>(__VA_ARGS__);      \
    case 6: return F<6>(__VA_ARGS__);      \
    case 7: return F<7>(__VA_ARGS__);      \
    case 8: return F<8>(__VA_ARGS__);      \
    default: return F##Large(__VA_ARGS__); \
  }
// Sizes 9–12 in functions of their own, out of line, so that the callers' code for the arms'
// 6–8 stays as it was.
#if defined(__GNUC__)
#define IKOPT_SMALL_DENSE_NOINLINE __attribute__((noinline))
#else
#define IKOPT_SMALL_DENSE_NOINLINE
#endif
#define IKOPT_SMALL_DENSE_DISPATCH_LARGE(F, ...) \
  switch (n) {                                   \
    case 9: return F<9>(__VA_ARGS__);            \
    case 10: return F<10>(__VA_ARGS__);          \
    case 11: return F<11>(__VA_ARGS__);          \
    case 12: return F<12>(__VA_ARGS__);          \
    default: return F<0>(__VA_ARGS__);           \
  }
IKOPT_SMALL_DENSE_NOINLINE inline bool CholeskyNLarge(Square& L, int n, double* dmin,
                                                      double* dmax) {
  IKOPT_SMALL_DENSE_DISPATCH_LARGE(CholeskyN, L, n, dmin, dmax)
}
IKOPT_SMALL_DENSE_NOINLINE inline void ForwardSolveNLarge(const Square& L, int n, double* v) {
  IKOPT_SMALL_DENSE_DISPATCH_LARGE(ForwardSolveN, L, n, v)
}
IKOPT_SMALL_DENSE_NOINLINE inline void BackSolveNLarge(const Square& L, int n, double* v) {
  IKOPT_SMALL_DENSE_DISPATCH_LARGE(BackSolveN, L, n, v)
}
#undef IKOPT_SMALL_DENSE_DISPATCH_LARGE

/// False unless every pivot L_ii² is positive and finite; *dmin, *dmax: the smallest and the
/// largest pivot L_ii².
IKOPT_SMALL_DENSE_NOINLINE inline bool Cholesky(Square& L, int n, double* dmin, double* dmax) {
  IKOPT_SMALL_DENSE_DISPATCH(CholeskyN, L, n, dmin, dmax)
}
inline void ForwardSolve(const Square& L, int n, double* v) {
  IKOPT_SMALL_DENSE_DISPATCH(ForwardSolveN, L, n, v)
}
inline void BackSolve(const Square& L, int n, double* v) {
  IKOPT_SMALL_DENSE_DISPATCH(BackSolveN, L, n, v)
}
#undef IKOPT_SMALL_DENSE_DISPATCH
#undef IKOPT_SMALL_DENSE_NOINLINE
inline void CholeskySolve(const Square& L, int n, double* v) {
  ForwardSolve(L, n, v);
  BackSolve(L, n, v);
}

// A q × n matrix A of full row rank with n = q + 1 (a 6-D pose on a 7-DOF arm),
// by Gaussian elimination with partial pivoting of its transpose: P Aᵀ = L U, L (n × q) unit
// lower trapezoidal, U (q × q) upper triangular, P the row permutation (the variables in pivot
// order; the last is the one the elimination leaves free). No Gram matrix A Aᵀ
// (whose condition number is the square of A's) and about a third of its arithmetic.
//   NullVectorN:       the unit z with A z = 0  (Lᵀ P z = 0, (P z)_q = 1, scaled).
//   SolveRowsN:        the solution of A x = b with (P x)_q = 0 (add a multiple of z for the
//                      others);  Uᵀ w = b, L₁ᵀ (P x)₁ = w.
//   SolveColumnsN:     Aᵀ y = c for c in the range of Aᵀ (the first q rows of L U y = P c).
struct TransposedLU {
  Square f;          // row s: variable perm[s]; L below the diagonal, U on and above it
  int perm[kSmallDense];
  double inv[kSmallDense];  // 1 / U_ss
  int q = 0;                // A's rows (its columns: q + 1)
};

// As the Cholesky above, templates on the size (Q > 0: q fixed at compile time, the loops
// unrolled; Q = 0: q at run time), here for q × (q + 1) matrices only.
/// Factors Aᵀ, A given by a(r, i) = A_ri (q rows, q + 1 columns). False if a pivot is not
/// finite or below `ratio` times the largest (A not of full row rank to that precision; the
/// caller takes a rank-revealing form).
template <int Q, typename RowAccess>
inline bool FactorTransposedN(RowAccess a, int q_rt, double ratio, TransposedLU* lu) {
  const int q = Q > 0 ? Q : q_rt, n = q + 1;
  lu->q = q;
  Square& T = lu->f;
  IKOPT_UNROLL
  for (int i = 0; i < n; ++i) {
    lu->perm[i] = i;
    IKOPT_UNROLL
    for (int r = 0; r < q; ++r) T[i][r] = a(r, i);
  }
  double umax = 0.0, umin = std::numeric_limits<double>::infinity();
  IKOPT_UNROLL
  for (int s = 0; s < q; ++s) {
    int piv = s;
    double best = std::abs(T[s][s]);
    IKOPT_UNROLL
    for (int i = s + 1; i < n; ++i) {
      if (std::abs(T[i][s]) > best) {
        best = std::abs(T[i][s]);
        piv = i;
      }
    }
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    if (piv != s) {
      IKOPT_UNROLL
      for (int r = 0; r < q; ++r) std::swap(T[s][r], T[piv][r]);
      std::swap(lu->perm[s], lu->perm[piv]);
    }
    umax = std::max(umax, best);
    umin = std::min(umin, best);
    const double inv = 1.0 / T[s][s];
    lu->inv[s] = inv;
    IKOPT_UNROLL
    for (int i = s + 1; i < n; ++i) {
      const double l = T[i][s] * inv;
      T[i][s] = l;
      IKOPT_UNROLL
      for (int r = s + 1; r < q; ++r) T[i][r] -= l * T[s][r];
    }
  }
  return umin > ratio * umax;
}

template <int Q>
inline void NullVectorN(const TransposedLU& lu, double* z) {
  const Square& T = lu.f;
  const int q = Q > 0 ? Q : lu.q;
  double y[kSmallDense];
  y[q] = 1.0;
  IKOPT_UNROLL
  for (int s = q - 1; s >= 0; --s) {
    double v = 0.0;
    IKOPT_UNROLL
    for (int i = s + 1; i <= q; ++i) v -= T[i][s] * y[i];
    y[s] = v;
  }
  double yy = 0.0;
  IKOPT_UNROLL
  for (int s = 0; s <= q; ++s) yy += y[s] * y[s];
  const double scale = 1.0 / std::sqrt(yy);
  IKOPT_UNROLL
  for (int s = 0; s <= q; ++s) z[lu.perm[s]] = y[s] * scale;
}

template <int Q>
inline void SolveRowsN(const TransposedLU& lu, const double* b, double* x) {
  const Square& T = lu.f;
  const int q = Q > 0 ? Q : lu.q;
  double w[kSmallDense];
  IKOPT_UNROLL
  for (int r = 0; r < q; ++r) {
    double v = b[r];
    IKOPT_UNROLL
    for (int c = 0; c < r; ++c) v -= T[c][r] * w[c];
    w[r] = v * lu.inv[r];
  }
  IKOPT_UNROLL
  for (int s = q - 1; s >= 0; --s) {
    double v = w[s];
    IKOPT_UNROLL
    for (int i = s + 1; i < q; ++i) v -= T[i][s] * w[i];
    w[s] = v;
  }
  IKOPT_UNROLL
  for (int s = 0; s < q; ++s) x[lu.perm[s]] = w[s];
  x[lu.perm[q]] = 0.0;
}

template <int Q>
inline void SolveColumnsN(const TransposedLU& lu, const double* c, double* y) {
  const Square& T = lu.f;
  const int q = Q > 0 ? Q : lu.q;
  double u[kSmallDense];
  IKOPT_UNROLL
  for (int s = 0; s < q; ++s) {
    double v = c[lu.perm[s]];
    IKOPT_UNROLL
    for (int i = 0; i < s; ++i) v -= T[s][i] * u[i];
    u[s] = v;
  }
  IKOPT_UNROLL
  for (int r = q - 1; r >= 0; --r) {
    double v = u[r];
    IKOPT_UNROLL
    for (int k = r + 1; k < q; ++k) v -= T[r][k] * y[k];
    y[r] = v * lu.inv[r];
  }
}

#undef IKOPT_UNROLL_FACTOR
#undef IKOPT_UNROLL  // this header's own, as IKOPT_SMALL_DENSE_DISPATCH

}  // namespace small_dense
}  // namespace ikopt
