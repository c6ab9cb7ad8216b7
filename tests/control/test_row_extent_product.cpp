// RowExtentProduct against Eigen's dense product, bit for bit (the oracle
// is the product the QP solver used before: A * x with A row-major).
#include "control/qp/row_extent_product.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace apfsim::control {
namespace {

using RowMatrix = RowExtentProduct::RowMatrix;

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

// A random matrix whose row r is nonzero only in its first extent_r columns,
// with zeros inside that prefix too, magnitudes over 1e-8..1e8 and pairs
// that cancel exactly.
RowMatrix staircase(int rows, int cols, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> extent(1, cols);
  RowMatrix A = RowMatrix::Zero(rows, cols);
  for (int r = 0; r < rows; ++r) {
    const int e = r % 7 == 0 ? cols : extent(*rng);
    for (int j = 0; j < e; ++j) {
      if (u(*rng) < -0.8) continue;  // an interior zero
      A(r, j) = u(*rng) * std::pow(10.0, 8.0 * u(*rng));
    }
    if (e >= 2 && r % 5 == 0) A(r, 1) = -A(r, 0);  // cancels against column 0 when x_0 = x_1
  }
  return A;
}

TEST(RowExtentProduct, MatchesEigensProductBitForBit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long saved = 0, dense = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int cols = 1 + trial % 45;  // odd and even widths
    const int rows = 1 + (trial * 37) % 300;
    const RowMatrix A = staircase(rows, cols, &rng);
    RowExtentProduct p;
    p.setup(A);
    dense += A.size();
    saved += A.size() - p.multiplications();
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd x(cols);
      for (int j = 0; j < cols; ++j) x(j) = u(rng) * std::pow(10.0, 6.0 * u(rng));
      if (k == 1 && cols >= 2) x(1) = x(0);
      if (k == 2) x.setZero();
      Eigen::VectorXd want = A * x;
      Eigen::VectorXd got;
      p.apply(A, x, &got);
      ASSERT_TRUE(same_bits(want, got)) << "trial " << trial << " x " << k << " (" << rows << " x " << cols << ")";
    }
  }
  EXPECT_GT(saved, dense / 3);  // the staircases' zeros are skipped, not multiplied
}

// A non-finite x is Eigen's product itself (0 * inf is NaN, not 0).
TEST(RowExtentProduct, NonFiniteInputIsEigensProduct) {
  std::mt19937_64 rng(5);
  const RowMatrix A = staircase(40, 12, &rng);
  RowExtentProduct p;
  p.setup(A);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(12);
  x(11) = std::numeric_limits<double>::infinity();
  Eigen::VectorXd want = A * x;
  Eigen::VectorXd got;
  p.apply(A, x, &got);
  ASSERT_EQ(want.size(), got.size());
  for (int r = 0; r < 40; ++r) {
    EXPECT_EQ(std::isnan(want(r)), std::isnan(got(r))) << r;
    if (!std::isnan(want(r))) {
      EXPECT_EQ(want(r), got(r)) << r;
    }
  }
}

}  // namespace
}  // namespace apfsim::control
