# Integration tests: the closed loop as the apfsim executable runs it.
add_executable(app_tests test_batch_queue.cpp test_modules.cpp test_flight.cpp test_moving_obstacles.cpp test_json_io.cpp test_apf_frame.cpp test_reproduce.cpp test_run_metrics.cpp test_paper_scenarios.cpp test_cli.cpp test_batch.cpp test_replan.cpp test_methods.cpp test_log_stream.cpp test_floating_origin.cpp test_replay.cpp)
target_link_libraries(app_tests PRIVATE apfsim_app GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE
  APFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  APFSIM_EXE="$<TARGET_FILE:apfsim>")
target_compile_options(app_tests PRIVATE ${APFSIM_WARNINGS})
add_dependencies(app_tests apfsim)
# Under APFSIM_SANITIZE the apfsim processes these tests start render
# images: the same system-library suppressions as the render tests.
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/render/lsan.supp:print_suppressions=0")

add_executable(bench_flight bench_flight.cpp)
target_link_libraries(bench_flight PRIVATE apfsim_app benchmark::benchmark)
target_compile_definitions(bench_flight PRIVATE APFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
