// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SinCosMany: s_i = sin x_i, c_i = cos x_i for n angles (radians) at once — the joint angles of
// one forward-kinematics pass (skeleton/kinematics.cc), which are known before the chain is
// walked.
//
// On x86-64 the pairs go through SLEEF's two-lane SSE2 sincos (Sleef_cinz_sincosd2_u35sse2:
// at most 3.5 ulp of error, and — the "cinz" form — the same bits on every x86-64 CPU, whatever
// its vector extensions, so answers stay reproducible across machines; an odd last angle goes in
// a pair with 0, so every angle takes the same function). 3.5 ulp (≤ 8e-16 relative) is below
// what the chain of 3 × 3 products of one pass rounds anyway, and FK still matches KDL to 1e-12
// (tests/kinematics_test.cc); the 1-ulp form (u10) costs 118 instructions a pair against 83
// (callgrind): 2.2–2.7 % of a mid-limit solve on Panda, UR5e, iiwa14 and the Atlas arm, with the
// same solve rates and largest errors on 10 000 targets each. Measured (callgrind, 8 angles in
// (−2.9, 2.9)), u10 took 595 instructions against 1357 for glibc's scalar sincos. Without SLEEF
// or SSE2, the C library's sin and cos (glibc: one sincos call).
//
// Thread-safety: a pure function of its arguments.
#pragma once

namespace ikopt {

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n; x, s and c must not overlap.
void SinCosMany(const double* x, double* s, double* c, int n);

}  // namespace ikopt
