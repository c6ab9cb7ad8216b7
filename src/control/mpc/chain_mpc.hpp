// One constant-snap MPC chain: the single-axis core of the MPC trackers
// (paper Sec. III-E, Eq. 8; after the MRS UAV system's MPC tracker).
// MpcTracker runs three of them (x, y, z), YawTracker one (heading).
//
// The chain is four integrators with state [p, v, a, j] and input snap s,
// discretised exactly for piecewise-constant snap over a step h:
//   p+ = p + v h + a h^2/2 + j h^3/6 + s h^4/24
//   v+ = v + a h + j h^2/2 + s h^3/6
//   a+ = a + j h + s h^2/2
//   j+ = j + s h
// Units are those of the coordinate p ("u": m for a position axis, rad for
// yaw); v is in u/s, a in u/s^2, j in u/s^3, s in u/s^4.
// The horizon has N steps: the first of dt_first_s (the 100 Hz control
// period), the other N-1 of dt_rest_s. Predicted state i (i = 1..N) lies at
// t + dt_first + (i-1) dt_rest, where the caller's reference sample i-1 is.
//
// Cost (sum over i = 1..N, k = 0..N-1):
//   q_p (p_i - r_i)^2 + q_v (v_i - rv_i)^2 + q_a a_i^2 + q_j j_i^2 + P w_k s_k^2
// where w_k = dt_k / dt_rest_s when scale_input_weight_by_dt (default) so the
// snap penalty approximates the time integral of s^2; without it the short
// first step would be penalised 20x more than its influence and the applied
// snap would be a small fraction of the planned one (sluggish tracking).
// Hard constraints: |v_i| <= v_max, |a_i| <= a_max, |j_i| <= j_max on every
// predicted state, |s_k| <= s_max on every input.
//
// Condensing: predicted states are X = Phi x0 + Gamma u, so the QP is in the
// N inputs only. Its Hessian and constraint matrix depend on the config only;
// configure() builds them and factors them (see qp/dense_qp.hpp) once. A tick
// builds the gradient and bounds (O(N^2)) and runs the warm-started QP.
//
// Extra constraint points: the predicted states lie 0.2 s apart, but the
// next ticks execute the start of the plan on the 10 ms grid. With the 0.2 s
// grid alone the plan may cross a bound between samples or reach it with an
// outward derivative, and a few ticks later the QP is infeasible. So v, a, j
// are also constrained every 10 ms up to 0.21 s ("near" points, exactly the
// states the next 20 ticks will output) and every 50 ms up to 1.21 s.
//
// Infeasibility (the initial state violates a limit, e.g. after reset(); or
// the moving grid leaves no exact solution): the hard QP is then provably
// infeasible and the tick re-solves a softened QP with six slacks >= 0, one
// per quantity (v, a, j) for the near points and one for the others, with
// L1 + L2 (exact) penalties, soft_penalty_near >> soft_penalty_far. The
// setpoints the next ticks output therefore leave the limits only when the
// dynamics force it (a start outside them), and come back as fast as the
// snap bound allows; far-horizon slack absorbs grid effects. The softened
// QP is always feasible. The tick still returns Ok (the setpoint is the
// optimal, dynamically consistent one); last_softened() reports it.
//
// If the QP does not converge (iteration limit) or is not finite, the tick
// returns kNotConverged / kNonFinite but still outputs a safe state: the
// snap the last successful plan had for the next step (0 after reset),
// clipped to +-s_max, and the new v, a, j clamped to max(limit, |previous|)
// (never pushed further out of bounds).
//
// Per-tick code (step(), hold()) does not allocate once configured (except
// to build an error message) and never throws.
#pragma once

#include "control/qp/dense_qp.hpp"
#include "core/types.hpp"

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace apfsim::control {

// The settings every chain of a tracker shares: horizon and timing, the
// input-weight scaling, the constraint grid, the reference governor, the QP
// solver and the softened re-solve. MpcConfig and ChainMpcConfig both
// derive from it, so these defaults are written once.
struct MpcSharedSettings {
  int horizon = 40;           // N, prediction steps
  double dt_first_s = 0.01;   // first step = control period [s]
  double dt_rest_s = 0.2;     // remaining N-1 steps [s]
  bool scale_input_weight_by_dt = true;  // w_k = dt_k / dt_rest_s (see the top of this file)

  // Extra constraint points between the predicted states (times from now):
  // the next ticks execute the start of the plan on a 10 ms grid, and the
  // 0.2 s grid alone lets the plan cross a bound between two samples or
  // arrive at it with an outward derivative, which makes later ticks
  // infeasible. Defaults: 19 points at 10 ms inside the first long step and
  // 15 at 50 ms up to 1.21 s: 74 points, 222 rows per axis, plus 53
  // intersample rows (below) = 275 general rows. Spacing 0 = off.
  double fine_constraint_spacing_s = 0.01;
  double fine_constraint_until_s = 0.21;
  double medium_constraint_spacing_s = 0.05;
  double medium_constraint_until_s = 1.21;
  // Rows |a_i + (h_i/2) j_i| <= a_max at points followed by a gap h_i > the
  // fine spacing: with them a stays within a_max in continuous time (no
  // overshoot hidden between constraint points).
  bool intersample_acceleration_rows = true;

  // Reference governor: each reference sample is clipped to within
  // v_max * (t_i + margin) of the current p. Unreachable references give the
  // same full-speed plan either way; clipping keeps the QP well scaled and
  // fast after far-away jumps. 0 disables.
  double reference_clip_margin_s = 1.0;  // [s]

  // QP solver.
  int max_qp_iterations = 500;        // active-set changes per chain and tick (cold far
                                      // jumps need up to ~250; steady tracking 0-2)
  double qp_primal_tolerance = 1e-9;  // row violation accepted [row units]

  // Softened re-solve (only when the hard QP is infeasible). Penalties are
  // L1 weights per unit of slack (the L2 weight is the same number).
  double soft_near_until_s = 0.21;  // points up to this time use the near slack [s]
  double soft_penalty_near = 1e6;   // near slacks: effectively hard
  double soft_penalty_far = 1e3;    // far slacks
};

// Scalar configuration of one chain: its weights and limits, in the chain's
// units (u: m for a position axis, rad for yaw), and the shared settings.
struct ChainMpcConfig : MpcSharedSettings {
  // Cost weights.
  double q_p = 1.0;     // on (p - r)^2                     [1/u^2]
  double q_v = 0.0;     // on (v - rv)^2, rv = 0 unless given [s^2/u^2] (MpcConfig::q_velocity)
  double q_a = 0.0;     // on a^2                           [s^4/u^2]
  double q_j = 0.0;     // on j^2                           [s^6/u^2]
  double p_snap = 1e-4; // on s^2 per dt_rest_s             [s^8/u^2]

  // Symmetric box limits.
  double v_max = 2.0;   // [u/s]
  double a_max = 1.0;   // [u/s^2]
  double j_max = 10.0;  // [u/s^3]
  double s_max = 40.0;  // [u/s^4]
};

class ChainMpc {
 public:
  // Reference samples: any inner stride, so that one coordinate of an array
  // of vectors can be passed without a copy.
  using ConstRef = Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<>>;

  // Validates the config, builds and factors the condensed QPs (hard and
  // softened). Not per-tick. Keeps the state, clears the plan (reset()).
  Status configure(const ChainMpcConfig& config);
  // Sets the state [p, v, a, j], clears the plan, the fallback input and
  // the warm starts.
  void reset(const Eigen::Vector4d& x);
  // Replaces the state but keeps the plan and the warm starts: for a state
  // that is the same motion re-expressed (a periodic coordinate shifted by
  // its period). The plan is in the inputs only, so it stays valid.
  void set_state(const Eigen::Vector4d& x) { x_ = x; }

  // One tick: ref_p has `horizon` samples at t + reference_offsets_s(); with
  // ref_v also the velocity references (used with q_v). Advances the state by
  // dt_first. On a bad reference (size, NaN) the chain is brought to a stop
  // around its current p (hold()) and kInvalidInput / kNonFinite returned.
  Status step(const ConstRef& ref_p);
  Status step(const ConstRef& ref_p, const ConstRef& ref_v);
  // One tick towards a stop around the current p (every reference sample = p).
  Status hold();

  const Eigen::Vector4d& state() const { return x_; }  // [p, v, a, j]
  int last_iterations() const { return last_iterations_; }  // QP iterations of the last tick
  bool last_softened() const { return last_softened_; }     // last tick used the soft QP
  // The last tick could not form a finite state and kept the previous one
  // (with j = 0); it returned kNonFinite.
  bool last_state_held() const { return last_state_held_; }
  const ChainMpcConfig& config() const { return config_; }
  bool configured() const { return configured_; }
  int horizon() const { return N_; }
  // Time offsets of the reference samples from the current time [s].
  std::vector<double> reference_offsets_s() const;
  // Predicted p at state i (0..N-1, i.e. after step i+1) of the last solved
  // plan, from the state that plan started at (reset() clears the inputs
  // but not that start state). Requires configured().
  double predicted_position(int i) const;

  // Exact constant-snap transition for one step of length h.
  static Eigen::Matrix4d transition(double h);
  static Eigen::Vector4d input_vector(double h);

 private:
  // A constraint point at time t from now: its state is phi x0 + gam z.
  struct ConstraintPoint {
    double t;
    Eigen::Matrix4d phi;
    Eigen::MatrixXd gam;  // 4 x N
  };

  // Builds the condensed model, the cost, the constraint rows and both QPs.
  Status build();
  // Steps of build(), in order.
  // Phi_ and Gamma_: predicted [p v a j] of every step from x0 and from z.
  void build_prediction();
  // Gx_, Fp_, Fv_ (gradient terms); returns the Hessian H (N x N, symmetrised).
  Eigen::MatrixXd build_cost();
  // Times of the predicted states from now, t_state[0] = 0 [s] (N + 1 values).
  std::vector<double> state_times() const;
  // The point tau [s] into step k (k >= 1), which starts at t0 [s] from now.
  ConstraintPoint point_in_step(int k, double t0, double tau);
  // Points every `spacing` [s] inside the steps 1.., up to `until` [s] from now.
  void add_fine_points(const std::vector<double>& t_state, double spacing, double until,
                       std::vector<ConstraintPoint>* pts);
  // Medium-spacing points up to medium_constraint_until_s where the fine ones do not reach.
  void add_medium_points(const std::vector<double>& t_state, std::vector<ConstraintPoint>* pts);
  // Every predicted state plus the fine and medium points, sorted by time.
  std::vector<ConstraintPoint> constraint_points();
  // (point, h/2) of the intersample acceleration rows (gaps wider than the fine spacing).
  std::vector<std::pair<int, double>> intersample_rows(
      const std::vector<ConstraintPoint>& pts) const;
  // Constraint matrix C (mc x N) with PhiC_, limit_ and the slack group of every row.
  Eigen::MatrixXd build_constraints(const std::vector<ConstraintPoint>& pts,
                                    const std::vector<std::pair<int, double>>& a_rows,
                                    std::vector<int>* group);
  // Sets up the softened QP: variables [z; six slacks] with penalties rho.
  Status setup_soft(const Eigen::MatrixXd& H, const Eigen::MatrixXd& C,
                    const std::vector<int>& group, const Eigen::VectorXd& rho,
                    const QpSettings& qs);
  // Sizes the per-tick work vectors and the results (no tick allocates).
  void size_work_vectors(int mc, const Eigen::VectorXd& rho);
  // Solves the QP for x0_, rp_ (and rv_): applied snap *u0, plan_z_ updated.
  Status solve(bool with_velocity, double* u0);
  // Governor, solve, state update; rp_ (and rv_) are filled.
  Status advance(bool with_velocity);

  ChainMpcConfig config_;
  bool configured_ = false;
  int N_ = 0;
  std::vector<double> dt_;     // step lengths
  std::vector<double> sigma_;  // input scaling u = sigma z
  std::vector<double> t_ref_;  // time of predicted state i+1 from now
  Eigen::Matrix4d A0_ = Eigen::Matrix4d::Identity();
  Eigen::Vector4d B0_ = Eigen::Vector4d::Zero();

  // Condensed model in the scaled inputs z (u_k = sigma_k z_k).
  Eigen::MatrixXd Phi_;     // 4N x 4 : predicted [p v a j] per step from x0
  Eigen::MatrixXd Gamma_;   // 4N x N : ... from z
  Eigen::MatrixXd Gx_;      // N x 4  : gradient term from x0
  Eigen::MatrixXd Fp_;      // N x N  : gradient term from position references
  Eigen::MatrixXd Fv_;      // N x N  : gradient term from velocity references
  Eigen::MatrixXd PhiC_;    // mc x 4 : constrained rows [v..; a..; j..] from x0
  Eigen::VectorXd limit_;   // mc     : per-row limit
  Eigen::VectorXd zmax_;    // N      : |z_k| <= zmax_k
  DenseQpSolver hard_, soft_;
  // Work vectors (sized in configure()).
  Eigen::VectorXd g_, lb_, ub_, lo_, hi_, rp_, rv_, cx_;
  Eigen::VectorXd gs_, lbs_, ubs_, los_, his_;
  QpResult res_, res_soft_;

  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();   // current state [p, v, a, j]
  Eigen::Vector4d x0_ = Eigen::Vector4d::Zero();  // state the last plan started from
  Eigen::VectorXd plan_z_;  // last plan (scaled inputs)
  double fallback_u_ = 0.0; // snap of the last successful plan for the next step
  int last_iterations_ = 0;
  bool last_softened_ = false;
  bool last_state_held_ = false;
};

}  // namespace apfsim::control
