// Dense convex QP solver (dual active-set, Goldfarb-Idnani family).
//
//   minimise   1/2 x' H x + g' x
//   subject to lb <= x <= ub            (box rows, "rows 0..n-1")
//              lA <= A x <= uA          (general rows, "rows n..n+mA-1")
//
// H must be symmetric positive definite. H and A are fixed at setup(): the
// solver factors H once and caches H^-1 and H^-1 A', so a solve only needs
// g and the bounds. Infinite bounds (+-inf) are allowed; lb <= ub, lA <= uA.
//
// Method: the dual active-set method of Goldfarb & Idnani, written on the
// Schur complement S = N_W' H^-1 N_W of the working set W (Cholesky factor
// with O(k^2) append / delete updates). Starting from the unconstrained
// minimiser -H^-1 g (or from a warm-start working set), the most violated
// constraint is added, dropping working constraints whose multiplier would
// become negative. Every iterate is dual feasible, the dual objective rises
// monotonically and the method ends in a finite number of steps with an
// exact (to rounding) KKT point, or proves the problem infeasible.
//
// Warm start: the working set of the previous solve is re-used. Its factor
// is kept from the last solve (S depends on W only, not on g or the bounds);
// multipliers that come out negative for the new data are dropped until the
// pair is dual feasible, and the method continues from there. A good guess
// (MPC from tick to tick) needs zero or a few active-set changes. The final
// KKT system gets one step of iterative refinement with the exact H.
// General rows are scaled to unit norm internally; tolerances are in those
// units.
//
// Multiplier convention: stationarity  H x + g + y_box + A' y_A = 0, with
// y > 0 where the upper bound is active and y < 0 where the lower one is.
//
// Per-solve code does not allocate once the solver has been set up and the
// result has been sized by a first solve (all work vectors are sized in
// setup(); failure messages fit the small-string buffer) and never throws.
#pragma once

#include "control/qp/row_extent_product.hpp"
#include "core/types.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <vector>

namespace apfsim::control {

struct QpSettings {
  int max_iterations = 200;          // active-set changes (adds + drops) per solve
  double primal_tolerance = 1e-9;    // max row violation accepted, in units of the row
                                     // (violation / ||row||_2)
  double dependency_tolerance = 1e-11;  // relative curvature under which a new row is
                                        // treated as linearly dependent on the working set
  int refinement_steps = 1;  // iterative-refinement steps on the final KKT system
  // Pick the row to add by violation / (hi - lo) instead of raw violation
  // (rows with finite ranges). Any violated row keeps the method exact; this
  // rule needs ~2x fewer active-set changes on MPC problems from a cold start.
  bool select_relative_to_range = true;
  // Fill QpResult's multipliers (y_box, y_A) and objective. Off, they are
  // left empty (size 0) and NaN, which saves a zero-fill of n + mA doubles
  // and an n x n product per solve; x, the working set and every later
  // solve are the same. The MPC reads only x.
  bool report_dual_and_objective = true;
};

struct QpResult {
  Status status;                 // kOk, kNotConverged, kInfeasible, kInvalidInput, kNonFinite
  int iterations = 0;            // active-set changes made in this solve
  Eigen::VectorXd x;             // solution (best iterate if not kOk)
  Eigen::VectorXd y_box;         // multipliers of the box rows (size n; see report_dual_and_objective)
  Eigen::VectorXd y_A;           // multipliers of the general rows (size mA)
  double objective = 0.0;        // 1/2 x'Hx + g'x at x
  int active_rows = 0;           // size of the final working set
};

class DenseQpSolver {
 public:
  // One working-set entry: row (0..n-1 box, n.. general) and which side is active.
  struct ActiveRow {
    int row = 0;
    int side = 1;  // +1 upper bound active, -1 lower bound active
  };

  // Factors H and caches H^-1, H^-1 A'. A may have zero rows. Clears warm start.
  Status setup(const Eigen::MatrixXd& H, const Eigen::MatrixXd& A, const QpSettings& settings = {});

  // Solves for this gradient and these bounds. When `warm_start` is true the
  // working set of the previous solve (or set_warm_start()) is tried first.
  // `result` is filled in all cases where sizes are valid.
  Status solve(const Eigen::VectorXd& g, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
               const Eigen::VectorXd& lA, const Eigen::VectorXd& uA, QpResult* result,
               bool warm_start = true);

  void clear_warm_start() {
    warm_.clear();
    factor_valid_ = false;
  }
  void set_warm_start(const std::vector<ActiveRow>& rows) {
    warm_ = rows;
    factor_valid_ = false;
  }
  const std::vector<ActiveRow>& last_active_set() const { return warm_; }

  int num_variables() const { return n_; }
  int num_general_rows() const { return mA_; }
  bool is_setup() const { return n_ > 0; }
  const QpSettings& settings() const { return settings_; }
  void set_settings(const QpSettings& s) { settings_ = s; }
  const Eigen::MatrixXd& hessian_inverse() const { return Hinv_; }

 private:
  // c_row' v
  double row_dot(int row, const Eigen::Ref<const Eigen::VectorXd>& v) const;
  // H^-1 c_row (unsigned; rows are scaled to unit norm internally)
  Eigen::MatrixXd::ConstColXpr hinv_row(int row) const {
    return row < n_ ? Hinv_.col(row) : MA_.col(row - n_);
  }
  // Direction data for adding (row, side): v = N_W' m_p, l = L^-1 v, r = S^-1 v,
  // curvature = m_p' n_p - l'l. Fills mp_, v_, l_, r_.
  // gpp_out: c_p' H^-1 c_p.
  double compute_add_direction(int row, int side, double* gpp_out);
  // Appends (row, side) using l_ and the curvature from compute_add_direction().
  void append_active(int row, int side, double curvature, double mu);
  void remove_active(int pos);
  // Signed, scaled bound beta of (row, side): the one-sided row is side*c'x <= beta.
  double beta(int row, int side) const;
  // Recomputes mu (S mu = N_W' x0 - beta) and x = x0 - M_W mu for the working set.
  void solve_working_set_eqp();
  // One step of iterative refinement of the working-set KKT system.
  void refine_working_set_eqp(const Eigen::VectorXd& g);
  void finalize(const Eigen::VectorXd& g, QpResult* result);

  // Steps of solve(), in order.
  // Sizes, NaN and lb <= ub / lA <= uA checks of the solve inputs.
  Status check_solve_inputs(const Eigen::VectorXd& g, const Eigen::VectorXd& lb,
                            const Eigen::VectorXd& ub, const Eigen::VectorXd& lA,
                            const Eigen::VectorXd& uA) const;
  // lo_ / hi_ from the bounds (general rows scaled by 1/||A_i||).
  void set_bounds(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, const Eigen::VectorXd& lA,
                  const Eigen::VectorXd& uA);
  // Initial working set: the kept factor, the factored warm_ rows, or empty.
  void start_working_set(bool warm_start);
  // Drops the most negative multiplier until none is; x_ set. Returns the drops.
  int make_dual_feasible();
  // Most violated row outside the working set (rows are unit-norm); false if none.
  bool most_violated_row(int* row, int* side);
  struct ViolatedRow {
    int row = -1;
    int side = 0;
    double value = 0.0;  // its (scaled) violation
  };
  void scan_violations(const double* s, int first, int count, double tol, bool rel, ViolatedRow* best) const;
  // Ratio test over the working set: index to drop (-1 if none), step *t2.
  int blocking_working_row(double* t2) const;
  // Step of length t: x along z = -(m_p - M_W r) if primal, mu down by t r.
  void take_step(bool primal, double t);
  // Adds (p, sp), possibly after dropping working rows (partial steps).
  Status add_violated_row(int p, int sp, int* iterations);
  // The primal loop: adds violated rows until x is feasible (optimal).
  Status primal_iterations(int* iterations);
  // Clean recomputation of mu and x from the final working set, then refinement.
  void polish(const Eigen::VectorXd& g, Status* status);
  // Keeps the final working set as the next warm start (factor still valid).
  void store_working_set();

  QpSettings settings_;
  int n_ = 0;
  int mA_ = 0;
  Eigen::MatrixXd H_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A_;  // unit rows
  Eigen::MatrixXd Hinv_;   // n x n
  Eigen::MatrixXd MA_;     // n x mA : H^-1 A'
  Eigen::VectorXd row_scale_A_;  // 1/||A_i||; A_ holds the normalised rows
  RowExtentProduct A_product_;   // A_ x without A_'s trailing zeros (most_violated_row)

  // Working set.
  int k_ = 0;
  std::vector<int> act_row_;
  std::vector<int> act_side_;
  std::vector<char> in_active_;  // per row
  Eigen::VectorXd mu_;           // >= 0, size n (max working set)
  Eigen::MatrixXd L_;            // Cholesky of S, lower, k_ x k_ used

  // Work vectors.
  Eigen::VectorXd x_, x0_, z_, mp_, v_, l_, r_, sA_, w_;
  // Current (scaled) bounds of all rows, set at the start of solve().
  Eigen::VectorXd lo_, hi_;
  std::vector<ActiveRow> warm_;
  bool factor_valid_ = false;  // L_ / act_* hold the factored working set warm_
  // mu_ and x_ are solve_working_set_eqp's for the current x0_, bounds and
  // working set (nothing has changed them since it ran).
  bool eqp_current_ = false;
};

}  // namespace apfsim::control
