add_executable(render_tests
  test_image.cpp
  test_plot.cpp
  test_scene.cpp
  test_tessellate.cpp
)
target_link_libraries(render_tests PRIVATE apfsim_render GTest::gtest GTest::gtest_main)
target_compile_options(render_tests PRIVATE ${APFSIM_WARNINGS})
# Rendering a few 1600x1200 scenes in software takes a few seconds.
# lsan.supp silences one-time allocations inside fontconfig/Mesa when built
# with sanitizers; harmless otherwise.
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

# Not a test: writes sample scene.png, xy.png, forces.png, compare.png.
add_executable(render_demo render_demo.cpp)
target_link_libraries(render_demo PRIVATE apfsim_render)
target_compile_options(render_demo PRIVATE ${APFSIM_WARNINGS})
