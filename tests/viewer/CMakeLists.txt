# The replay page's writer: its encodings, the data against closed-form
# values, and the page's assembly.
add_executable(viewer_tests test_encode.cpp test_replay_data.cpp)
target_link_libraries(viewer_tests PRIVATE apfsim_viewer GTest::gtest GTest::gtest_main)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(viewer_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(viewer_tests PRIVATE ${APFSIM_WARNINGS})
gtest_discover_tests(viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
