add_executable(core_tests test_types.cpp test_motion.cpp)
target_link_libraries(core_tests PRIVATE apfsim_core GTest::gtest_main)
target_compile_options(core_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(core_tests)
