# apfsim_render: offscreen 3D scene renders (OSMesa, legacy GL) and 2D plots
# (cairo), PNG in and out (libpng). Depends on core only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(APFSIM_OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(APFSIM_CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(APFSIM_PNG REQUIRED IMPORTED_TARGET libpng)

add_library(apfsim_render
  bar_plot.cpp
  chart.cpp
  cairo_util.cpp
  camera.cpp
  force_plot.cpp
  gl_context_osmesa.cpp
  image.cpp
  plot.cpp
  scene.cpp
  scene_bounds.cpp
  scene_camera.cpp
  scene_draw.cpp
  scene_geometry.cpp
  tessellate.cpp
  xy_plot.cpp
)
target_include_directories(apfsim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(apfsim_render
  PUBLIC apfsim_core
  PRIVATE PkgConfig::APFSIM_OSMESA PkgConfig::APFSIM_CAIRO PkgConfig::APFSIM_PNG)
target_compile_options(apfsim_render PRIVATE ${APFSIM_WARNINGS})
set_target_properties(apfsim_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
