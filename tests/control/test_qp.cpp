// Tests of the dense dual active-set QP solver: closed-form cases, KKT
// conditions on seeded random convex QPs, warm start, infeasibility.
#include "control/qp/dense_qp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace apfsim::control {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct RandomQp {
  MatrixXd H, A;
  VectorXd g, lb, ub, lA, uA;
};

// Feasible by construction: bounds are placed around a random point x_f.
RandomQp make_random_qp(std::mt19937& rng, int n, int mA, double cond_exp) {
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  RandomQp q;
  MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = nd(rng);
  // Spread the spectrum: H = Q diag(10^(cond_exp * u)) Q'.
  Eigen::HouseholderQR<MatrixXd> qr(M);
  MatrixXd Q = qr.householderQ();
  VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = std::pow(10.0, cond_exp * ud(rng));
  q.H = Q * d.asDiagonal() * Q.transpose();
  q.H = 0.5 * (q.H + q.H.transpose()).eval();
  q.A.resize(mA, n);
  for (int i = 0; i < mA; ++i)
    for (int j = 0; j < n; ++j) q.A(i, j) = nd(rng);
  q.g.resize(n);
  for (int i = 0; i < n; ++i) q.g(i) = 10.0 * nd(rng);
  VectorXd xf(n);
  for (int i = 0; i < n; ++i) xf(i) = nd(rng);
  q.lb = xf;
  q.ub = xf;
  for (int i = 0; i < n; ++i) {
    q.lb(i) -= ud(rng) < 0.1 ? kInf : 0.05 + 2.0 * ud(rng);
    q.ub(i) += ud(rng) < 0.1 ? kInf : 0.05 + 2.0 * ud(rng);
  }
  VectorXd af = q.A * xf;
  q.lA = af;
  q.uA = af;
  for (int i = 0; i < mA; ++i) {
    q.lA(i) -= ud(rng) < 0.2 ? kInf : 0.05 + 2.0 * ud(rng);
    q.uA(i) += ud(rng) < 0.2 ? kInf : 0.05 + 2.0 * ud(rng);
  }
  return q;
}

struct KktErrors {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
};

KktErrors kkt(const RandomQp& q, const QpResult& r) {
  KktErrors e;
  const VectorXd& x = r.x;
  VectorXd res = q.H * x + q.g + r.y_box;
  if (q.A.rows() > 0) res += q.A.transpose() * r.y_A;
  const double scale = 1.0 + q.g.cwiseAbs().maxCoeff();
  e.stationarity = res.cwiseAbs().maxCoeff() / scale;
  auto check_row = [&](double s, double lo, double hi, double y, double rownorm) {
    const double viol = std::max({0.0, s - hi, lo - s}) / rownorm;
    e.primal = std::max(e.primal, viol);
    // y > 0 needs the upper side active, y < 0 the lower one.
    if (y > 0 && !std::isfinite(hi)) e.dual = std::max(e.dual, y);
    if (y < 0 && !std::isfinite(lo)) e.dual = std::max(e.dual, -y);
    if (y > 0 && std::isfinite(hi)) e.complementarity = std::max(e.complementarity, y * std::abs(hi - s));
    if (y < 0 && std::isfinite(lo)) e.complementarity = std::max(e.complementarity, -y * std::abs(s - lo));
  };
  for (int i = 0; i < x.size(); ++i) check_row(x(i), q.lb(i), q.ub(i), r.y_box(i), 1.0);
  if (q.A.rows() > 0) {
    VectorXd s = q.A * x;
    for (int i = 0; i < s.size(); ++i)
      check_row(s(i), q.lA(i), q.uA(i), r.y_A(i), q.A.row(i).norm());
  }
  return e;
}

TEST(DenseQp, UnconstrainedEqualsNewtonStep) {
  std::mt19937 rng(1);
  RandomQp q = make_random_qp(rng, 12, 0, 3.0);
  DenseQpSolver s;
  ASSERT_TRUE(s.setup(q.H, q.A).ok());
  VectorXd lb = VectorXd::Constant(12, -kInf), ub = VectorXd::Constant(12, kInf);
  QpResult r;
  ASSERT_TRUE(s.solve(q.g, lb, ub, q.lA, q.uA, &r).ok());
  VectorXd expected = -q.H.ldlt().solve(q.g);
  EXPECT_LT((r.x - expected).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff()));
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.active_rows, 0);
}

TEST(DenseQp, OneActiveBoundClosedForm) {
  // Unconstrained optimum violates x_2 <= b; the solution is the projection of
  // the Newton point onto x_2 = b in the H metric.
  std::mt19937 rng(2);
  RandomQp q = make_random_qp(rng, 8, 0, 2.0);
  const VectorXd xu = -q.H.ldlt().solve(q.g);
  const MatrixXd Hinv = q.H.inverse();
  const int i = 2;
  const double b = xu(i) - 1.0;
  VectorXd lb = VectorXd::Constant(8, -kInf), ub = VectorXd::Constant(8, kInf);
  ub(i) = b;
  VectorXd expected = xu - Hinv.col(i) * (xu(i) - b) / Hinv(i, i);
  DenseQpSolver s;
  ASSERT_TRUE(s.setup(q.H, q.A).ok());
  QpResult r;
  ASSERT_TRUE(s.solve(q.g, lb, ub, q.lA, q.uA, &r).ok());
  EXPECT_LT((r.x - expected).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff()));
  EXPECT_NEAR(r.x(i), b, 1e-12 * (1.0 + std::abs(b)));
  EXPECT_GT(r.y_box(i), 0.0);  // upper bound active: positive multiplier
  EXPECT_EQ(r.active_rows, 1);
}

TEST(DenseQp, DiagonalBoxIsClipping) {
  const int n = 6;
  MatrixXd H = VectorXd::LinSpaced(n, 1.0, 6.0).asDiagonal();
  VectorXd g(n);
  g << -10, 10, -0.5, 0.5, -30, 0;
  VectorXd lb = VectorXd::Constant(n, -1.0), ub = VectorXd::Constant(n, 1.0);
  DenseQpSolver s;
  ASSERT_TRUE(s.setup(H, MatrixXd(0, n)).ok());
  QpResult r;
  ASSERT_TRUE(s.solve(g, lb, ub, VectorXd(0), VectorXd(0), &r).ok());
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(r.x(i), std::clamp(-g(i) / H(i, i), -1.0, 1.0), 1e-12);
  }
}

class DenseQpRandom : public ::testing::TestWithParam<bool> {};

TEST_P(DenseQpRandom, RandomConvexQpsSatisfyKkt) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> nd(2, 40);
  int solved = 0;
  long total_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = nd(rng);
    const int mA = std::uniform_int_distribution<int>(0, 4 * n)(rng);
    const double cond = (trial % 4) * 2.0;  // condition numbers 1, 1e2, 1e4, 1e6
    RandomQp q = make_random_qp(rng, n, mA, cond);
    DenseQpSolver s;
    QpSettings st;
    st.max_iterations = 1000;
    st.select_relative_to_range = GetParam();
    ASSERT_TRUE(s.setup(q.H, q.A, st).ok());
    QpResult r;
    Status status = s.solve(q.g, q.lb, q.ub, q.lA, q.uA, &r);
    ASSERT_TRUE(status.ok()) << "trial " << trial << ": " << status.message;
    KktErrors e = kkt(q, r);
    EXPECT_LT(e.stationarity, 1e-8) << "trial " << trial;
    EXPECT_LT(e.primal, 1e-8) << "trial " << trial;
    EXPECT_LT(e.dual, 1e-12) << "trial " << trial;
    EXPECT_LT(e.complementarity, 1e-7) << "trial " << trial;
    total_active += r.active_rows;
    ++solved;
  }
  EXPECT_EQ(solved, 300);
  EXPECT_GT(total_active, 300 * 3);  // the sweep really exercises active constraints
}

INSTANTIATE_TEST_SUITE_P(SelectionRules, DenseQpRandom, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? std::string("RelativeToRange") : std::string("MaxViolation");
                         });

TEST(DenseQp, WarmStartReusesActiveSet) {
  std::mt19937 rng(77);
  RandomQp q = make_random_qp(rng, 30, 90, 2.0);
  DenseQpSolver s;
  ASSERT_TRUE(s.setup(q.H, q.A).ok());
  QpResult cold, warm;
  ASSERT_TRUE(s.solve(q.g, q.lb, q.ub, q.lA, q.uA, &cold, false).ok());
  ASSERT_GT(cold.active_rows, 0);
  // Same problem again: the working set is already optimal.
  ASSERT_TRUE(s.solve(q.g, q.lb, q.ub, q.lA, q.uA, &warm, true).ok());
  EXPECT_EQ(warm.iterations, 0);
  EXPECT_LT((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-9);
  // Slightly perturbed gradient: warm start needs fewer changes than cold.
  std::normal_distribution<double> nd(0.0, 0.05);
  VectorXd g2 = q.g;
  for (int i = 0; i < g2.size(); ++i) g2(i) += nd(rng);
  QpResult cold2, warm2;
  DenseQpSolver s2;
  ASSERT_TRUE(s2.setup(q.H, q.A).ok());
  ASSERT_TRUE(s2.solve(g2, q.lb, q.ub, q.lA, q.uA, &cold2, false).ok());
  ASSERT_TRUE(s.solve(g2, q.lb, q.ub, q.lA, q.uA, &warm2, true).ok());
  EXPECT_LT((warm2.x - cold2.x).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(warm2.iterations, cold2.iterations);
}

TEST(DenseQp, EqualityAndDuplicateRows) {
  // x0 + x1 = 1 (as lA = uA), the same row duplicated, and x >= 0.
  MatrixXd H = MatrixXd::Identity(3, 3);
  VectorXd g(3);
  g << -2, -1, 0.5;
  MatrixXd A(3, 3);
  A << 1, 1, 0, 1, 1, 0, 2, 2, 0;
  VectorXd lA(3), uA(3);
  lA << 1, 1, -kInf;
  uA << 1, 1, 2;
  VectorXd lb = VectorXd::Zero(3), ub = VectorXd::Constant(3, kInf);
  DenseQpSolver s;
  ASSERT_TRUE(s.setup(H, A).ok());
  QpResult r;
  ASSERT_TRUE(s.solve(g, lb, ub, lA, uA, &r).ok());
  EXPECT_NEAR(r.x(0), 1.0, 1e-10);
  EXPECT_NEAR(r.x(1), 0.0, 1e-10);
  EXPECT_NEAR(r.x(2), 0.0, 1e-10);
  RandomQp q{H, A, g, lb, ub, lA, uA};
  KktErrors e = kkt(q, r);
  EXPECT_LT(e.stationarity, 1e-10);
  EXPECT_LT(e.primal, 1e-10);
}

TEST(DenseQp, DetectsInfeasibility) {
  MatrixXd H = MatrixXd::Identity(2, 2);
  VectorXd g = VectorXd::Zero(2);
  MatrixXd A(1, 2);
  A << 1, 1;
  VectorXd lA(1), uA(1);
  lA << 3.0;
  uA << kInf;
  VectorXd lb = VectorXd::Zero(2), ub = VectorXd::Ones(2);
  DenseQpSolver s;
  ASSERT_TRUE(s.setup(H, A).ok());
  QpResult r;
  Status st = s.solve(g, lb, ub, lA, uA, &r);
  EXPECT_EQ(st.code, Status::Code::kInfeasible);
  EXPECT_TRUE(r.x.allFinite());
}

TEST(DenseQp, RejectsBadInput) {
  DenseQpSolver s;
  MatrixXd H(2, 2);
  H << 1, 0, 0, -1;
  EXPECT_EQ(s.setup(H, MatrixXd(0, 2)).code, Status::Code::kInvalidInput);
  ASSERT_TRUE(s.setup(MatrixXd::Identity(2, 2), MatrixXd(0, 2)).ok());
  QpResult r;
  VectorXd g(2);
  g << std::nan(""), 0;
  EXPECT_FALSE(s.solve(g, VectorXd::Zero(2), VectorXd::Ones(2), VectorXd(0), VectorXd(0), &r).ok());
  EXPECT_FALSE(s.solve(VectorXd::Zero(3), VectorXd::Zero(2), VectorXd::Ones(2), VectorXd(0),
                       VectorXd(0), &r)
                   .ok());
}

TEST(DenseQp, IterationLimitReturnsBestIterate) {
  std::mt19937 rng(5);
  RandomQp q = make_random_qp(rng, 20, 60, 1.0);
  DenseQpSolver s;
  QpSettings st;
  st.max_iterations = 1;
  ASSERT_TRUE(s.setup(q.H, q.A, st).ok());
  QpResult r;
  Status status = s.solve(q.g, q.lb, q.ub, q.lA, q.uA, &r, false);
  if (!status.ok()) {
    EXPECT_EQ(status.code, Status::Code::kNotConverged);
  }
  EXPECT_TRUE(r.x.allFinite());
  EXPECT_LE(r.iterations, 1);
}


// check_solve_inputs folds its scans into one pass per pair of vectors; the
// verdicts and their order are those of checking one after the other: a NaN
// anywhere (or a non-finite g) first, then lb > ub, then lA > uA.
TEST(DenseQp, InputChecksReportNaNFirstThenCrossedBoundsThenCrossedRows) {
  DenseQpSolver s;
  MatrixXd A(2, 3);
  A << 1, 1, 0, 0, 1, 1;
  ASSERT_TRUE(s.setup(MatrixXd::Identity(3, 3), A).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const VectorXd g = VectorXd::Zero(3), lb = -VectorXd::Ones(3), ub = VectorXd::Ones(3);
  const VectorXd lA = -VectorXd::Ones(2), uA = VectorXd::Ones(2);
  QpResult r;
  auto solve = [&](VectorXd g2, VectorXd lb2, VectorXd ub2, VectorXd lA2, VectorXd uA2) {
    const Status st = s.solve(g2, lb2, ub2, lA2, uA2, &r);
    return std::make_pair(st.code, st.message);
  };
  using C = Status::Code;
  EXPECT_EQ(solve(g, lb, ub, lA, uA).first, C::kOk);
  VectorXd crossed_b = ub, crossed_A = uA, nan_A = uA, inf_g = g, inf_b = ub;
  crossed_b(2) = -2.0;
  crossed_A(1) = -2.0;
  nan_A(1) = nan;
  inf_g(0) = kInf;
  inf_b(0) = kInf;
  EXPECT_EQ(solve(g, lb, crossed_b, lA, nan_A), std::make_pair(C::kNonFinite, std::string("qp: NaN input")));
  EXPECT_EQ(solve(inf_g, lb, ub, lA, uA), std::make_pair(C::kNonFinite, std::string("qp: NaN input")));
  EXPECT_EQ(solve(g, lb, crossed_b, lA, crossed_A), std::make_pair(C::kInfeasible, std::string("qp: lb > ub")));
  EXPECT_EQ(solve(g, lb, ub, lA, crossed_A), std::make_pair(C::kInfeasible, std::string("qp: lA > uA")));
  EXPECT_EQ(solve(g, lb, inf_b, lA, uA).first, C::kOk);  // an infinite bound is no bound
  for (int i = 0; i < 3; ++i) {
    VectorXd nan_lb = lb;
    nan_lb(i) = nan;
    EXPECT_EQ(solve(g, nan_lb, ub, lA, uA).first, C::kNonFinite) << i;
  }
}


// The checks go over two pairs at a time and then a scalar tail: a NaN in
// either bound, or a crossing, is found at every position of vectors of
// every length from 1 to 9, in the box rows and in the general rows.
TEST(DenseQp, InputChecksFindANaNOrACrossingAtEveryPosition) {
  using C = Status::Code;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int n = 1; n <= 9; ++n) {
    DenseQpSolver s;
    const MatrixXd A = MatrixXd::Ones(n, n) + MatrixXd::Identity(n, n);
    ASSERT_TRUE(s.setup(MatrixXd::Identity(n, n), A).ok());
    const VectorXd g = VectorXd::Zero(n), lo = -VectorXd::Ones(n), up = VectorXd::Ones(n);
    QpResult r;
    ASSERT_TRUE(s.solve(g, lo, up, lo, up, &r).ok()) << n;
    for (int i = 0; i < n; ++i) {
      for (int which = 0; which < 4; ++which) {
        VectorXd lb = lo, ub = up, lA = lo, uA = up;
        VectorXd* v[4] = {&lb, &ub, &lA, &uA};
        (*v[which])(i) = nan;
        EXPECT_EQ(s.solve(g, lb, ub, lA, uA, &r).code, C::kNonFinite) << n << " " << i << " " << which;
      }
      VectorXd crossed = lo;
      crossed(i) = 2.0;
      EXPECT_EQ(s.solve(g, crossed, up, lo, up, &r).message, "qp: lb > ub") << n << " " << i;
      EXPECT_EQ(s.solve(g, lo, up, crossed, up, &r).message, "qp: lA > uA") << n << " " << i;
    }
  }
}


// Without the dual report a solver gives the same plans bit for bit, the
// same iteration counts and the same warm starts over a sequence of solves
// (the MPC's use), and says plainly that it reported nothing else.
TEST(DenseQp, WithoutTheDualReportEverySolveIsTheSameBitForBit) {
  std::mt19937 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    RandomQp q = make_random_qp(rng, 8 + trial % 5, 6 + trial % 7, 3.0);
    QpSettings quiet;
    quiet.report_dual_and_objective = false;
    DenseQpSolver full, lean;
    ASSERT_TRUE(full.setup(q.H, q.A).ok());
    ASSERT_TRUE(lean.setup(q.H, q.A, quiet).ok());
    QpResult rf, rl;
    for (int k = 0; k < 10; ++k) {
      for (int i = 0; i < q.g.size(); ++i) q.g(i) += nd(rng);
      const Status sf = full.solve(q.g, q.lb, q.ub, q.lA, q.uA, &rf, k > 0);
      const Status sl = lean.solve(q.g, q.lb, q.ub, q.lA, q.uA, &rl, k > 0);
      ASSERT_EQ(sf.code, sl.code);
      ASSERT_EQ(rf.x.size(), rl.x.size());
      EXPECT_EQ(0, std::memcmp(rf.x.data(), rl.x.data(), sizeof(double) * static_cast<size_t>(rf.x.size())));
      EXPECT_EQ(rf.iterations, rl.iterations);
      EXPECT_EQ(rf.active_rows, rl.active_rows);
      EXPECT_EQ(rl.y_box.size(), 0);
      EXPECT_EQ(rl.y_A.size(), 0);
      EXPECT_TRUE(std::isnan(rl.objective));
      EXPECT_EQ(rf.y_box.size(), q.g.size());
    }
  }
}

}  // namespace
}  // namespace apfsim::control
