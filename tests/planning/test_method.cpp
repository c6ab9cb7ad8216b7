// The avoidance-method interface (planning/method/): the registry, and the
// built-in ApfMethod against the supervisor it was split from (an oracle:
// the same forces give the same command and the same reference).
#include "planning/apf/supervisor.hpp"
#include "planning/method/apf_method.hpp"
#include "planning/method/avoidance_method.hpp"
#include "planning/toppra/toppra.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <random>

namespace apfsim::planning {
namespace {

TEST(MethodRegistry, ListsTheBuiltInsFirstInTheirOrder) {
  const std::vector<MethodInfo> all = registered_methods();
  ASSERT_GE(all.size(), 3u);
  EXPECT_EQ(all[0].name, "modified");
  EXPECT_EQ(all[1].name, "conventional");
  EXPECT_EQ(all[2].name, "khatib");
  for (const MethodInfo& m : all) {
    EXPECT_FALSE(m.description.empty()) << m.name;
    ASSERT_TRUE(m.factory) << m.name;
    EXPECT_NE(m.factory(), nullptr) << m.name;
  }
}

TEST(MethodRegistry, GivenABadOrTakenNameThenRegistrationFails) {
  auto factory = [] { return std::unique_ptr<AvoidanceMethod>(new ApfMethod(ApfMethod::Variant::kModified)); };
  EXPECT_FALSE(register_method({"modified", "taken", factory}));
  EXPECT_FALSE(register_method({"", "empty", factory}));
  EXPECT_FALSE(register_method({"Has Space", "bad characters", factory}));
  EXPECT_FALSE(register_method({"no_factory", "no factory", nullptr}));
  EXPECT_TRUE(register_method({"registry_test_copy", "a copy of modified", factory}));
  const MethodInfo* m = find_method("registry_test_copy");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->description, "a copy of modified");
  EXPECT_EQ(find_method("nope"), nullptr);
  EXPECT_FALSE(register_method({"registry_test_copy", "again", factory}));
}

MethodContext context(const std::vector<double>& offsets) {
  MethodContext c;
  c.supervisor.v_max_mps = Vec3::Constant(2.0);
  c.offsets_s = offsets;
  c.route_W_m = {Vec3(0, 0, 2), Vec3(30, 0, 2)};
  return c;
}

TEST(ApfMethod, ConventionalAndKhatibDropTheRotationalGain) {
  for (auto v : {ApfMethod::Variant::kConventional, ApfMethod::Variant::kKhatib}) {
    ApfMethod m(v);
    ASSERT_TRUE(m.reset(context({0.01})).ok());
    EXPECT_EQ(m.params().k_rr, 0.0);
  }
  ApfMethod mod(ApfMethod::Variant::kModified);
  ASSERT_TRUE(mod.reset(context({0.01})).ok());
  EXPECT_EQ(mod.params().k_rr, ApfParams{}.k_rr);
}

// Oracle: for random single-obstacle ticks, ApfMethod + execute gives the
// reference ApfSupervisor::tick gives with the forces computed by hand, in
// every command reading.
TEST(ApfMethod, SeededSweepMatchesTheSupervisorItWasSplitFrom) {
  const Trajectory traj = test::straight_line_30m();
  const std::vector<double> offsets{0.01, 0.21, 0.41, 1.01};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (ApfCommand cmd : {ApfCommand::kVelocity, ApfCommand::kVelocityCorrection, ApfCommand::kGoalPoint,
                         ApfCommand::kCorrection}) {
    MethodContext c = context(offsets);
    c.supervisor.command = cmd;
    ApfMethod method(ApfMethod::Variant::kModified);
    ASSERT_TRUE(method.reset(c).ok());
    ApfSupervisor exec, oracle;
    ASSERT_TRUE(exec.configure(c.supervisor, &traj, offsets).ok());
    ASSERT_TRUE(oracle.configure(c.supervisor, &traj, offsets).ok());
    for (int k = 0; k < 200; ++k) {
      const double t = 0.01 * k;
      const Vec3 q(3 + 0.01 * k, 0.3 * u(rng), 2 + 0.5 * u(rng));
      std::vector<PerceivedObstacle> obs(1);
      obs[0].nearest_W_m = q + Vec3(3 + 2 * u(rng), 2 * u(rng), 0.3 * u(rng));
      obs[0].centroid_W_m = obs[0].nearest_W_m + Vec3(0.5, 0, 0);
      MethodObservation o;
      o.t_s = t;
      o.state.p_W_m = q;
      o.p_sensor_W_m = q;
      o.p_virtual_W_m = q + Vec3(0.05, 0, 0);
      o.plan = &traj;
      o.plan_time_s = t;
      o.planned = traj.sample(t);
      o.phi_rad = 0.0;
      o.obstacles = &obs;
      o.goal_W_m = Vec3(30, 0, 2);
      std::vector<Vec3> ref_m, ref_o;
      const SupervisorTick& a = exec.execute(t, method.command(o), q, Vec3::Zero(), o.p_virtual_W_m, &ref_m);
      SupervisorInput in;
      in.t_s = t;
      in.q_W_m = q;
      in.p_virtual_W_m = o.p_virtual_W_m;
      in.forces = compute_repulsive_forces(q, 0.0, obs, ApfParams{});
      in.goal_W_m = o.goal_W_m;
      const SupervisorTick& b = oracle.tick(in, &ref_o);
      ASSERT_EQ(a.active, b.active) << apf_command_name(cmd) << " tick " << k;
      ASSERT_EQ(ref_m.size(), ref_o.size());
      for (size_t i = 0; i < ref_m.size(); ++i) EXPECT_EQ(ref_m[i], ref_o[i]) << apf_command_name(cmd) << " tick " << k;
      EXPECT_EQ(method.apf_forces()->f_t, in.forces.f_t);
    }
  }
}

TEST(ApfSupervisorExecute, GivenAnyMethodsCommandThenTheReferenceFollowsItsKind) {
  const Trajectory traj = test::straight_line_30m();
  SupervisorConfig c;
  ApfSupervisor s;
  const std::vector<double> tau{0.0, 0.5};
  ASSERT_TRUE(s.configure(c, &traj, tau).ok());
  std::vector<Vec3> r;
  const Vec3 q(1, 2, 3), pv(1.1, 2, 3);
  MotionCommand cmd;
  EXPECT_FALSE(s.execute(1.0, cmd, q, Vec3::Zero(), pv, &r).active);
  EXPECT_EQ(r[1], traj.sample(1.5).p_W_m);
  cmd = {MotionCommand::Kind::kVelocity, Vec3(0, 1, 0)};
  const SupervisorTick& k = s.execute(1.01, cmd, q, Vec3::Zero(), pv, &r);
  EXPECT_TRUE(k.active && k.switched_on);
  EXPECT_EQ(r[1], pv + Vec3(0, 0.5, 0));
  cmd = {MotionCommand::Kind::kGoalPoint, Vec3(5, 5, 5)};
  s.execute(1.02, cmd, q, Vec3::Zero(), pv, &r);
  EXPECT_EQ(r[0], Vec3(5, 5, 5));
  EXPECT_EQ(r[1], Vec3(5, 5, 5));
  cmd = {MotionCommand::Kind::kOffset, Vec3(0, 0, 1)};
  s.execute(1.03, cmd, q, Vec3::Zero(), pv, &r);
  EXPECT_EQ(r[1], traj.sample(1.53).p_W_m + Vec3(0, 0, 1));
  const SupervisorTick& off = s.execute(1.04, MotionCommand{}, q, Vec3::Zero(), pv, &r);
  EXPECT_TRUE(off.switched_off);
  EXPECT_NEAR(off.t_o_s, 0.03, 1e-12);
}

}  // namespace
}  // namespace apfsim::planning
