#include "control/qp/row_extent_product.hpp"

#include <algorithm>

namespace apfsim::control {

namespace {
// The kernel this file reproduces: two chains per row (2-double packets).
constexpr bool kTwoDoublePackets = Eigen::internal::packet_traits<double>::size == 2;
}  // namespace

void RowExtentProduct::setup(const RowMatrix& A) {
  const int cols = static_cast<int>(A.cols());
  len_.assign(static_cast<size_t>(A.rows()), cols);
  multiplications_ = 0;
  for (int r = 0; r < A.rows(); ++r) {
    int last = cols - 1;
    while (last >= 0 && A(r, last) == 0.0) --last;
    int len = last + 1;
    len += len % 2;  // whole packets
    if (len > cols) len = cols;
    len_[static_cast<size_t>(r)] = len;
    multiplications_ += len;
  }
}

void RowExtentProduct::apply(const RowMatrix& A, const Eigen::VectorXd& x, Eigen::VectorXd* y) const {
  const int rows = static_cast<int>(A.rows());
  const int cols = static_cast<int>(A.cols());
  // One row: Eigen takes its dot product instead, which sums in another order.
  if (!kTwoDoublePackets || rows < 2 || !x.allFinite() || static_cast<int>(len_.size()) != rows) {
    y->noalias() = A * x;
    return;
  }
  y->resize(rows);
  // Eigen's own packet primitives, as its kernel calls them: one packet
  // {even, odd} per row, pmadd over the column pairs in order, predux, then
  // the scalar tail. Four rows at a time share the loads of x over the
  // pairs all four hold (the rows' own order of operations is unchanged).
  using Eigen::internal::pmadd;
  using Eigen::internal::ploadu;
  using Packet = Eigen::internal::packet_traits<double>::type;
  const double* b = x.data();
  const int even_cols = cols - cols % 2;
  const Packet zero = Eigen::internal::pset1<Packet>(0.0);
  auto pairs_end = [&](int r) {
    const int len = len_[static_cast<size_t>(r)];
    return len < even_cols ? len : even_cols;
  };
  auto row = [&](int r) { return A.data() + static_cast<Eigen::Index>(r) * cols; };
  auto finish = [&](int r, Packet c, int from) {
    const double* a = row(r);
    const int end = pairs_end(r);
    for (int j = from; j < end; j += 2) c = pmadd(ploadu<Packet>(a + j), ploadu<Packet>(b + j), c);
    double s = Eigen::internal::predux(c);
    if (len_[static_cast<size_t>(r)] == cols && end < cols) s += a[cols - 1] * b[cols - 1];  // Eigen's scalar tail
    (*y)(r) = s;
  };
  int r = 0;
  for (; r + 4 <= rows; r += 4) {
    const int common = std::min(std::min(pairs_end(r), pairs_end(r + 1)), std::min(pairs_end(r + 2), pairs_end(r + 3)));
    const double *a0 = row(r), *a1 = row(r + 1), *a2 = row(r + 2), *a3 = row(r + 3);
    Packet c0 = zero, c1 = zero, c2 = zero, c3 = zero;
    for (int j = 0; j < common; j += 2) {
      const Packet bj = ploadu<Packet>(b + j);
      c0 = pmadd(ploadu<Packet>(a0 + j), bj, c0);
      c1 = pmadd(ploadu<Packet>(a1 + j), bj, c1);
      c2 = pmadd(ploadu<Packet>(a2 + j), bj, c2);
      c3 = pmadd(ploadu<Packet>(a3 + j), bj, c3);
    }
    finish(r, c0, common);
    finish(r + 1, c1, common);
    finish(r + 2, c2, common);
    finish(r + 3, c3, common);
  }
  for (; r < rows; ++r) finish(r, zero, 0);
}

}  // namespace apfsim::control
