add_executable(planning_tests
  test_cubic_spline_path.cpp
  test_toppra.cpp
  test_toppra_properties.cpp
  test_apf_forces.cpp
  test_supervisor.cpp
  test_replanner.cpp
  test_method.cpp
)
target_link_libraries(planning_tests PRIVATE apfsim_planning GTest::gtest_main)
target_compile_options(planning_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(planning_tests)

add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE apfsim_planning benchmark::benchmark_main)
target_compile_options(bench_planning PRIVATE ${APFSIM_WARNINGS})
