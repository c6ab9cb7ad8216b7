add_executable(scenario_tests test_scenario.cpp test_schema.cpp test_rotors.cpp test_motion_keys.cpp)
target_link_libraries(scenario_tests PRIVATE apfsim_scenario apfsim_sim yaml-cpp GTest::gtest_main)
target_compile_definitions(scenario_tests PRIVATE APFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(scenario_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(scenario_tests)

# The malformed-input corpus in tests/bad_inputs (one test per file).
get_filename_component(APFSIM_BAD_INPUTS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../bad_inputs ABSOLUTE)
add_executable(bad_input_tests test_bad_inputs.cpp)
target_link_libraries(bad_input_tests PRIVATE apfsim_scenario GTest::gtest_main)
target_compile_definitions(bad_input_tests PRIVATE APFSIM_BAD_INPUTS_DIR="${APFSIM_BAD_INPUTS_DIR}")
target_compile_options(bad_input_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(bad_input_tests)

# world.random: generated worlds (determinism, clear radius, path check).
add_executable(random_world_tests test_random_world.cpp)
target_link_libraries(random_world_tests PRIVATE apfsim_scenario apfsim_sim GTest::gtest_main)
target_compile_options(random_world_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(random_world_tests)
