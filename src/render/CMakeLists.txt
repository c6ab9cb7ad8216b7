# apfsim_render: offscreen 3D scene renders (OSMesa, legacy GL) and 2D plots
# (cairo), PNG in and out (libpng). Depends on core only. The GL half (the
# OSMesa context and the GL passes) is the module apfsim_gl
# (libapfsim_gl.so beside apfsim), which render_scene loads on first use, so
# that a process that draws no scene never maps OSMesa and LLVM (scene_gl.hpp).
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
  gl_module.cpp
  image.cpp
  plot.cpp
  scene.cpp
  scene_bounds.cpp
  scene_camera.cpp
  scene_geometry.cpp
  tessellate.cpp
  xy_plot.cpp
)
target_include_directories(apfsim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(apfsim_render
  PUBLIC apfsim_core
  PRIVATE PkgConfig::APFSIM_CAIRO PkgConfig::APFSIM_PNG ${CMAKE_DL_LIBS})
target_compile_options(apfsim_render PRIVATE ${APFSIM_WARNINGS})
set_target_properties(apfsim_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(apfsim_render PRIVATE
  APFSIM_GL_MODULE_BUILD_PATH="${CMAKE_BINARY_DIR}/libapfsim_gl.so")

# camera.cpp is compiled into both (the GL passes need its matrices), so that
# the module does not link apfsim_render and apfsim_render can depend on it.
add_library(apfsim_gl MODULE camera.cpp gl_context_osmesa.cpp scene_draw.cpp scene_gl.cpp)
target_include_directories(apfsim_gl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(apfsim_gl PRIVATE apfsim_core PkgConfig::APFSIM_OSMESA)
target_compile_options(apfsim_gl PRIVATE ${APFSIM_WARNINGS})
set_target_properties(apfsim_gl PROPERTIES
  PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Whatever links apfsim_render needs the module at run time.
add_dependencies(apfsim_render apfsim_gl)
