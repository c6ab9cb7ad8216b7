#include "sim/vehicle_model.hpp"

#include "support/scratch_dir.hpp"

#include "support/kopterworx_rotors.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace apfsim;

TEST(VehicleModel, KopterworxLoadsWithPaperDimensions) {
  sim::VehicleModel m;
  ASSERT_TRUE(sim::load_vehicle_model(sim::default_urdf_path(), test::kopterworx_rotors(), &m).ok());
  EXPECT_EQ(m.name, "kopterworx");
  EXPECT_DOUBLE_EQ(m.params.mass_kg, 9.5);
  ASSERT_EQ(m.params.rotors.size(), 4u);
  // Spin directions alternate around the frame so yaw torques cancel at hover.
  int sum = 0;
  for (const auto& r : m.params.rotors) sum += r.spin_dir;
  EXPECT_EQ(sum, 0);
  // 1.2 m x 1.2 m footprint: rotor disks (r = 0.23) at +-0.37 m.
  EXPECT_NEAR(2 * m.params.half_extents_m.x(), 1.2, 1e-9);
  EXPECT_NEAR(2 * m.params.half_extents_m.y(), 1.2, 1e-9);
  EXPECT_NEAR(2 * m.params.half_extents_m.z(), 0.45, 1e-9);
  EXPECT_NEAR(m.params.p_B_lidar_m.z(), 0.189, 1e-12);
  EXPECT_NEAR(m.params.inertia_B_kgm2(2, 2), 1.05, 1e-12);
  EXPECT_FALSE(m.visual_mesh.empty());
  EXPECT_DOUBLE_EQ(m.params.rotors[0].thrust_max_N, 50.0);
}

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  return test::write_scratch("vm", name, text);
}
}  // namespace

TEST(VehicleModel, MissingFileIsAClearError) {
  sim::VehicleModel m;
  const Status s = sim::load_vehicle_model("/nonexistent/robot.urdf", test::kopterworx_rotors(), &m);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("/nonexistent/robot.urdf"), std::string::npos);
  EXPECT_NE(s.message.find("not found"), std::string::npos);
}

TEST(VehicleModel, NotAUrdf) {
  sim::VehicleModel m;
  const Status s = sim::load_vehicle_model(write_tmp("x.urdf", "hello: world\n"), test::kopterworx_rotors(), &m);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("not a URDF"), std::string::npos);
}

TEST(VehicleModel, MovingJointIsRejected) {
  sim::VehicleModel m;
  const std::string urdf = R"(<robot name="r"><link name="a"><inertial><mass value="1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><box size="1 1 1"/></geometry></collision></link>
    <link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>)";
  const Status s = sim::load_vehicle_model(write_tmp("j.urdf", urdf), test::kopterworx_rotors(), &m);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("not fixed"), std::string::npos) << s.message;
}

TEST(VehicleModel, GivenRotorLinkTheUrdfLacksThenTheErrorNamesTheRotorsFileAndTheLink) {
  sim::VehicleModel m;
  RotorConstants rc = test::kopterworx_rotors();
  rc.spin_dir[2].first = "rotor_7";
  const Status s = sim::load_vehicle_model(sim::default_urdf_path(), rc, &m);
  EXPECT_EQ(s.message, rc.source + ": rotors.rotor_7: no such link in " + sim::default_urdf_path());
  // apply_rotor_constants alone replaces the rotors of an earlier application.
  ASSERT_TRUE(sim::load_urdf_model(sim::default_urdf_path(), &m).ok());
  EXPECT_TRUE(m.params.rotors.empty());
  ASSERT_TRUE(sim::apply_rotor_constants(test::kopterworx_rotors(), &m).ok());
  ASSERT_TRUE(sim::apply_rotor_constants(test::kopterworx_rotors(), &m).ok());
  EXPECT_EQ(m.params.rotors.size(), 4u);
  EXPECT_EQ(m.params.linear_drag_Nspm, Vec3(0.35, 0.35, 0.6));
}
