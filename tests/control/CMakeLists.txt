add_executable(control_tests
  test_qp.cpp
  test_row_extent_product.cpp
  test_mpc.cpp
  test_yaw_tracker.cpp
  test_mixer.cpp
  test_pid.cpp
  test_alloc.cpp
)
target_link_libraries(control_tests PRIVATE apfsim_control GTest::gtest GTest::gtest_main)
target_compile_options(control_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(control_tests DISCOVERY_TIMEOUT 60)

# Benchmarks (Google Benchmark; not a ctest).
add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE apfsim_control benchmark::benchmark)
target_compile_options(bench_control PRIVATE ${APFSIM_WARNINGS})
