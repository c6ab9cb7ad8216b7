// The frame of the APF's inputs (issue: "Frame mismatch"). The clusters'
// nearest points are the points nearest the LiDAR origin, so Eqs. 3 and 6 are
// evaluated there. A VLP-16's nearest rings on a vertical wall lie at +-1 deg
// elevation from the sensor, so a level vehicle in front of a wall feels a
// vertical force of at most tan(1 deg) of the horizontal one. Evaluated at the
// centre of mass, 0.19 m below the sensor, both rings of a wall nearer than
// about 11 m lie above q and the force points down (the first wave's dives).
#include "app/sensing.hpp"
#include "planning/apf/apf_forces.hpp"
#include "sim/vehicle_model.hpp"
#include "test_util.hpp"

#include <cmath>

using namespace apfsim;

namespace {

constexpr double kTan1Deg = 0.017455064928217585;  // tan(1 deg), the nearest ring's elevation
constexpr double kFloatPoints = 1e-5;  // the cloud's points are floats: relative error of the ratio

scenario::Scenario wall_at(double x_face_m) {
  const std::string yaml = "name: frame\nuav: {start: [0, 0, 2], v_max: [2, 2, 2], a_max: [1, 1, 1]}\n"
                           "mission: {waypoints: [[-10, 0, 2]]}\n"
                           "world: {obstacles: [{box: {size: [1, 20, 8], xyz: [" +
                           std::to_string(x_face_m + 0.5) + ", 0, 4]}}]}\n";
  scenario::Scenario s;
  const Status st = scenario::load_scenario_from_string(yaml, test::source_path("tests/app/frame.yaml"), {}, &s);
  EXPECT_TRUE(st.ok()) << st.message;
  return s;
}

struct Seen {
  planning::ApfForces at_sensor, at_com;
};

Seen forces_before_wall(double x_face_m, double k_rr) {
  const scenario::Scenario s = wall_at(x_face_m);
  sim::VehicleModel vehicle;
  EXPECT_TRUE(sim::load_vehicle_model(s.uav.urdf, s.uav.rotors, &vehicle).ok());
  std::unique_ptr<app::Sensing> sensing;
  EXPECT_TRUE(app::Sensing::create(s, nullptr, &sensing).ok());
  const Vec3 p_com = s.uav.start_W_m;
  const Vec3 p_sensor = p_com + vehicle.params.p_B_lidar_m;  // level: R_WB = I
  const auto& obstacles = sensing->scan(p_sensor, Mat3::Identity(), 0.0);
  EXPECT_GE(obstacles.size(), 1u);
  planning::ApfParams p;
  p.k_rr = k_rr;
  Seen seen;
  seen.at_sensor = planning::compute_repulsive_forces(p_sensor, 0.0, obstacles, p);
  seen.at_com = planning::compute_repulsive_forces(p_com, 0.0, obstacles, p);
  return seen;
}

}  // namespace

TEST(ApfFrame, GivenLevelVehicleBeforeWallWhenEvaluatedAtSensorThenVerticalForceAtMostTanOneDegree) {
  for (double x_face : {3.0, 6.0, 9.0, 12.0}) {
    for (double k_rr : {0.0, 1720.0}) {
      const Seen seen = forces_before_wall(x_face, k_rr);
      const Vec3& f = seen.at_sensor.f_t;
      const double f_xy = f.head<2>().norm();
      ASSERT_GT(f_xy, 0.0) << x_face;
      EXPECT_LE(std::abs(f.z()), (kTan1Deg + kFloatPoints) * seen.at_sensor.f_rt.head<2>().norm())
          << "wall face at x = " << x_face << " m, k_rr " << k_rr << ": F_t = " << f.transpose();
    }
  }
}

TEST(ApfFrame, GivenLevelVehicleBeforeNearWallWhenEvaluatedAtCentreOfMassThenPushedDown) {
  // The bias the first wave flew with: the rings lie above the centre of mass.
  for (double x_face : {3.0, 6.0, 9.0}) {
    const Seen seen = forces_before_wall(x_face, 0.0);
    const Vec3& f = seen.at_com.f_t;
    EXPECT_LT(f.z(), 0.0) << "wall face at x = " << x_face << " m";  // always down, whatever the ring chosen
  }
}
