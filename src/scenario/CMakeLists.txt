find_package(yaml-cpp REQUIRED)
add_library(apfsim_scenario STATIC scenario.cpp obstacle_reader.cpp point_checks.cpp resolved_yaml.cpp schema.cpp random_world.cpp random_path_check.cpp random_motion.cpp rotors.cpp yaml_document.cpp yaml_section.cpp)
# The scenario holds the components' own configs and enums (planning,
# perception, the MPC's control::MpcConfig, the LiDAR's sim::LidarConfig).
target_link_libraries(apfsim_scenario PUBLIC apfsim_core apfsim_planning apfsim_control apfsim_perception apfsim_lidar
  PRIVATE apfsim_sim yaml-cpp)
target_compile_options(apfsim_scenario PRIVATE ${APFSIM_WARNINGS})
