// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The small dense kernels (solver/small_dense.h) against Eigen's dense decompositions on random
// matrices of every size the solvers use them at: the Cholesky and its solves, and the transposed
// LU of a q × (q + 1) matrix (null vector, row solve, column solve), at compile-time sizes and at
// the run-time form, and its refusal of a matrix without full row rank.
#include "solver/small_dense.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace ikopt {
namespace {

using small_dense::Square;

Eigen::MatrixXd Random(int rows, int cols, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd A(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) A(i, j) = u(*rng);
  }
  return A;
}

// Dot2: the two interleaved partial sums (even terms, odd terms, then an odd count's last
// term), bit for bit as written out here, at every length of the fixed forms and beyond; and
// the dot product to rounding.
TEST(SmallDense, Dot2IsTheTwoLaneSumAtEveryLength) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n <= 19; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd a(n), b(n);
      for (int i = 0; i < n; ++i) a[i] = u(rng), b[i] = u(rng) * std::pow(10.0, trial % 7);
      double s0 = 0.0, s1 = 0.0;
      int k = 0;
      for (; k + 2 <= n; k += 2) {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
      }
      double expected = s0 + s1;
      if (k < n) expected += a[k] * b[k];
      const double got = small_dense::Dot2(a.data(), b.data(), n);
      EXPECT_EQ(got, expected) << "n = " << n;
      EXPECT_NEAR(got, a.dot(b), 1e-14 * (1.0 + a.cwiseAbs().dot(b.cwiseAbs()))) << "n = " << n;
    }
  }
}

TEST(SmallDense, CholeskySolvesAsEigenLlt) {
  std::mt19937 rng(7);
  for (int n = 1; n <= small_dense::kSmallDense; ++n) {
    const Eigen::MatrixXd B = Random(n, n, &rng);
    const Eigen::MatrixXd A = B * B.transpose() + Eigen::MatrixXd::Identity(n, n);
    Square L;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j) L[i][j] = A(i, j);
    }
    double dmin = 0.0, dmax = 0.0;
    ASSERT_TRUE(small_dense::Cholesky(L, n, &dmin, &dmax)) << "n = " << n;
    const Eigen::VectorXd b = Random(n, 1, &rng);
    Eigen::VectorXd x = b;
    small_dense::CholeskySolve(L, n, x.data());
    EXPECT_LT((x - A.llt().solve(b)).norm(), 1e-12 * (1.0 + x.norm())) << "n = " << n;
    EXPECT_GT(dmin, 0.0);
    EXPECT_GE(dmax, dmin);
  }
}

// One size of the transposed LU; Q = 0 takes the run-time form.
template <int Q>
void CheckTransposedLu(int q, std::mt19937* rng) {
  const int n = q + 1;
  const Eigen::MatrixXd A = Random(q, n, rng);
  small_dense::TransposedLU lu;
  auto row = [&](int r, int i) { return A(r, i); };
  ASSERT_TRUE(small_dense::FactorTransposedN<Q>(row, q, 1e-8, &lu)) << "q = " << q;
  // The null vector: unit, A z = 0, and the same line as the last right singular vector.
  Eigen::VectorXd z(n);
  small_dense::NullVectorN<Q>(lu, z.data());
  EXPECT_NEAR(z.norm(), 1.0, 1e-14) << "q = " << q;
  EXPECT_LT((A * z).norm(), 1e-12) << "q = " << q;
  const Eigen::VectorXd v = A.jacobiSvd(Eigen::ComputeFullV).matrixV().col(n - 1);
  EXPECT_NEAR(std::abs(v.dot(z)), 1.0, 1e-10) << "q = " << q;
  // A x = b.
  const Eigen::VectorXd b = Random(q, 1, rng);
  Eigen::VectorXd x(n);
  small_dense::SolveRowsN<Q>(lu, b.data(), x.data());
  EXPECT_LT((A * x - b).norm(), 1e-11 * (1.0 + x.norm())) << "q = " << q;
  // Aᵀ y = c for c in the range of Aᵀ gives back the y that made it.
  const Eigen::VectorXd y0 = Random(q, 1, rng);
  const Eigen::VectorXd c = A.transpose() * y0;
  Eigen::VectorXd y(q);
  small_dense::SolveColumnsN<Q>(lu, c.data(), y.data());
  EXPECT_LT((y - y0).norm(), 1e-10 * (1.0 + y0.norm())) << "q = " << q;
}

TEST(SmallDense, TransposedLuOfAWideMatrixAtEverySize) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    CheckTransposedLu<5>(5, &rng);
    CheckTransposedLu<6>(6, &rng);
    CheckTransposedLu<7>(7, &rng);
    for (int q = 1; q < small_dense::kSmallDense; ++q) CheckTransposedLu<0>(q, &rng);
  }
}

TEST(SmallDense, TransposedLuRefusesRowsThatAreNotIndependent) {
  std::mt19937 rng(13);
  Eigen::MatrixXd A = Random(6, 7, &rng);
  A.row(4) = 0.5 * A.row(1) - 2.0 * A.row(3);  // rank 5
  small_dense::TransposedLU lu;
  auto row = [&](int r, int i) { return A(r, i); };
  EXPECT_FALSE(small_dense::FactorTransposedN<6>(row, 6, 1e-8, &lu));
  EXPECT_FALSE(small_dense::FactorTransposedN<0>(row, 6, 1e-8, &lu));
  A.row(2).setZero();  // a zero row
  EXPECT_FALSE(small_dense::FactorTransposedN<6>(row, 6, 1e-8, &lu));
}

}  // namespace
}  // namespace ikopt
