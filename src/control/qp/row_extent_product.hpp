// y = A x for a row-major A whose rows end in runs of zeros, bit for bit as
// Eigen's own product and without multiplying those zeros.
//
// The MPC's constraint rows are causal: the state at time t depends only on
// the inputs of the steps that start before t, so row r is zero after its
// first len_r columns (a fine point 10 ms ahead has 2 nonzeros, the last
// predicted state all N). The dense product spends two thirds of its work
// on those zeros.
//
// Exactness: Eigen 3.4's row-major matrix-vector kernel with 2-double
// packets (SSE2, the build's baseline) sums each row in two chains, the
// even and the odd columns, each from 0 in column order, then adds the two
// (and the last column of an odd width after that). A trailing product is
// 0 * x_j = +-0 for finite x_j, and adding +-0 changes no partial sum of
// these chains (a nonzero s + +-0 is s, and a chain that starts at +0 stays
// +0). So summing the same chains only up to len_r, rounded up to even,
// gives every row's value bit for bit. For a non-finite x, a single row
// (Eigen takes a dot product then) or a build with other packets, apply()
// is Eigen's product itself. The test
// RowExtentProduct.MatchesEigensProductBitForBit holds the two equal.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace apfsim::control {

class RowExtentProduct {
 public:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // Records the length of every row's prefix that holds its nonzeros.
  void setup(const RowMatrix& A);
  // *y = A x (y sized to A.rows()). A must be the matrix given to setup().
  void apply(const RowMatrix& A, const Eigen::VectorXd& x, Eigen::VectorXd* y) const;
  // Multiplications apply() makes with a finite x, against A.size() for the dense product.
  long multiplications() const { return multiplications_; }

 private:
  std::vector<int> len_;  // per row: columns summed (even, or all columns)
  long multiplications_ = 0;
};

}  // namespace apfsim::control
