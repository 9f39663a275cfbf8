// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// skeleton/sin_cos.h: SinCosMany within 1 ulp-scale of the C library's sin and cos for every
// count (pairs and an odd last angle), over joint-angle ranges and beyond; each angle's result
// does not depend on its position in the batch.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "skeleton/sin_cos.h"

namespace ikopt {
namespace {

TEST(SinCosMany, MatchesTheCLibraryToRounding) {
  std::mt19937_64 rng(5);
  for (double span : {1e-8, 1.0, 3.2, 7.0, 100.0}) {
    std::uniform_real_distribution<double> u(-span, span);
    for (int n = 0; n <= 9; ++n) {
      std::vector<double> x(n), s(n), c(n);
      for (double& v : x) v = u(rng);
      SinCosMany(x.data(), s.data(), c.data(), n);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(s[i], std::sin(x[i]), 4e-16 * std::max(1.0, std::abs(x[i]) / 4)) << x[i];
        EXPECT_NEAR(c[i], std::cos(x[i]), 4e-16 * std::max(1.0, std::abs(x[i]) / 4)) << x[i];
      }
    }
  }
}

TEST(SinCosMany, ExactValuesAndSymmetry) {
  const double x[5] = {0.0, -0.0, 1.0, -1.0, M_PI / 2};
  double s[5], c[5];
  SinCosMany(x, s, c, 5);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(c[1], 1.0);
  EXPECT_EQ(s[2], -s[3]) << "sin is odd bit for bit";
  EXPECT_EQ(c[2], c[3]) << "cos is even bit for bit";
  EXPECT_NEAR(s[4], 1.0, 1e-16);
}

TEST(SinCosMany, AnAngleGivesTheSameBitsAtAnyPositionInTheBatch) {
  const double a = 0.7390851332151607;
  for (int n = 1; n <= 5; ++n) {
    for (int pos = 0; pos < n; ++pos) {
      std::vector<double> x(n, 0.25), s(n), c(n);
      x[pos] = a;
      SinCosMany(x.data(), s.data(), c.data(), n);
      double s1, c1;
      SinCosMany(&a, &s1, &c1, 1);
      EXPECT_EQ(s[pos], s1) << "n " << n << " position " << pos;
      EXPECT_EQ(c[pos], c1) << "n " << n << " position " << pos;
    }
  }
}

}  // namespace
}  // namespace ikopt
