// Custom avoidance methods in the run loop (planning/method/): a method that
// only follows the plan flies S1 into the wall (paired with modified, which
// avoids it); a copy of conventional built on the interface reproduces the
// built-in run byte for byte and its diagnostics become m_<name> columns.
#include "planning/method/apf_method.hpp"
#include "test_util.hpp"

#include <sstream>

using namespace apfsim;

namespace {

class FollowOnly : public planning::AvoidanceMethod {
 public:
  Status reset(const planning::MethodContext&) override { return Status::Ok(); }
  planning::MotionCommand command(const planning::MethodObservation&) override { return {}; }
};

// conventional, re-registered under another name, with two diagnostics.
class ConventionalCopy : public planning::AvoidanceMethod {
 public:
  Status reset(const planning::MethodContext& c) override {
    ticks_ = 0;
    return inner_.reset(c);
  }
  planning::MotionCommand command(const planning::MethodObservation& o) override {
    ++ticks_;
    clusters_ = o.obstacles ? static_cast<double>(o.obstacles->size()) : 0.0;
    return inner_.command(o);
  }
  const planning::ApfForces* apf_forces() const override { return inner_.apf_forces(); }
  std::vector<std::string> diagnostic_names() const override { return {"ticks", "clusters"}; }
  std::vector<double> diagnostics() const override { return {static_cast<double>(ticks_), clusters_}; }

 private:
  planning::ApfMethod inner_{planning::ApfMethod::Variant::kConventional};
  long ticks_ = 0;
  double clusters_ = 0;
};

void register_test_methods() {
  planning::register_method({"test_follow_only", "follows the plan whatever it sees",
                             [] { return std::unique_ptr<planning::AvoidanceMethod>(new FollowOnly); }});
  planning::register_method({"test_conventional_copy", "conventional on the interface, with diagnostics",
                             [] { return std::unique_ptr<planning::AvoidanceMethod>(new ConventionalCopy); }});
}

app::Method method(const std::string& name) {
  app::Method m;
  EXPECT_TRUE(app::parse_method(name, &m)) << name;
  return m;
}

}  // namespace

TEST(CustomMethods, UnregisteredNameIsNotAMethod) {
  app::Method m;
  EXPECT_FALSE(app::parse_method("test_not_registered", &m));
}

TEST(CustomMethods, FollowOnlyOnS1ShouldCrash) {
  register_test_methods();
  const auto r = test::fly(test::load("scenarios/s1_wall.yaml"), method("test_follow_only"));
  EXPECT_EQ(r.summary.status, app::RunStatus::kCollision);
  EXPECT_EQ(r.summary.apf_activations, 0);
  EXPECT_EQ(app::method_name(r.summary.method), "test_follow_only");
}

TEST(CustomMethods, ModifiedOnS1ShouldAvoid) {
  const auto r = test::fly(test::load("scenarios/s1_wall.yaml"), app::Method::kModified);
  EXPECT_EQ(r.summary.status, app::RunStatus::kReachedGoal);
}

TEST(CustomMethods, ConventionalCopyReproducesTheBuiltInByteForByte) {
  register_test_methods();
  const scenario::Scenario s = test::load("scenarios/s3_cylinders.yaml");
  const auto a = test::fly(s, app::Method::kConventional);
  const auto b = test::fly(s, method("test_conventional_copy"));
  ASSERT_EQ(a.log.size(), b.log.size());
  ASSERT_EQ(b.diagnostic_names, (std::vector<std::string>{"ticks", "clusters"}));
  EXPECT_EQ(app::log_csv_header(b.diagnostic_names),
            app::log_csv_header().substr(0, app::log_csv_header().size() - 1) + ",m_ticks,m_clusters\n");
  for (size_t i = 0; i < a.log.size(); ++i) {
    std::string row = app::log_csv_row(b.log[i]);
    ASSERT_EQ(b.log[i].diagnostics.size(), 2u);
    EXPECT_EQ(b.log[i].diagnostics[0], static_cast<double>(i + 1));
    EXPECT_EQ(b.log[i].diagnostics[1], static_cast<double>(b.log[i].clusters));
    row.erase(row.rfind(',', row.rfind(',') - 1));  // drop the two m_ cells
    ASSERT_EQ(row + "\n", app::log_csv_row(a.log[i])) << "row " << i;
  }
  EXPECT_EQ(a.summary.status, b.summary.status);
  EXPECT_EQ(a.summary.path_length_m, b.summary.path_length_m);
}
