add_executable(sim_tests test_vehicle_model.cpp test_physics.cpp test_clearance.cpp test_moving_obstacles.cpp
  test_mesh_loader.cpp)
# test_moving_obstacles.cpp reads the Bullet objects' poses.
target_link_libraries(sim_tests PRIVATE apfsim_sim PkgConfig::BULLET GTest::gtest_main)
target_compile_definitions(sim_tests PRIVATE APFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(sim_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(sim_tests)
