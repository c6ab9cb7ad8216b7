# Simulated LiDAR tests: scan pattern, closed-form ray casts on both back
# ends, scan counts against analytic geometry, noise, Bullet-vs-Embree oracle
# (static and moving obstacles).
add_executable(lidar_tests
  scan_pattern_test.cpp
  ray_caster_test.cpp
  lidar_test.cpp
  backend_agreement_test.cpp
  moving_obstacles_test.cpp
  pcd_test.cpp)
# test_worlds.hpp builds Bullet worlds for the reference caster.
target_link_libraries(lidar_tests PRIVATE apfsim_lidar PkgConfig::BULLET GTest::gtest_main)
target_compile_options(lidar_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(lidar_tests DISCOVERY_TIMEOUT 60)
