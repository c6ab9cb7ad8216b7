# apfsim_viewer: the self-contained replay pages `apfsim view` writes
# (web/FORMAT.md). Depends on core and render (tessellation). The page's
# JavaScript is web/*.js bundled with three.js from node_modules/ by esbuild
# (both from npm: package.json, package-lock.json, `npm ci` in
# tools/setup.sh) and embedded in the library with the template and the
# stylesheet, so the binary writes pages with no files beside it.
find_package(nlohmann_json 3 REQUIRED)

add_library(apfsim_viewer STATIC encode.cpp replay_page.cpp)
target_include_directories(apfsim_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(apfsim_viewer PUBLIC apfsim_core apfsim_render PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(apfsim_viewer PRIVATE ${APFSIM_WARNINGS})

if(APFSIM_VIEWER)
  set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
  set(modules ${PROJECT_SOURCE_DIR}/node_modules)
  # esbuild's own executable (npm's install step makes it the native binary).
  set(esbuild ${modules}/.bin/esbuild)
  if(NOT EXISTS ${esbuild} OR NOT EXISTS ${modules}/three/package.json)
    message(FATAL_ERROR "apfsim_viewer: needs node_modules/ with three and esbuild: run tools/setup.sh "
                        "(it runs npm ci), or configure with -DAPFSIM_VIEWER=OFF for a build without `apfsim view`")
  endif()
  file(GLOB web_js CONFIGURE_DEPENDS ${web}/*.js)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/web)
  set(bundles ${out}/replay.bundle.js ${out}/report.bundle.js)
  add_custom_command(
    OUTPUT ${bundles}
    COMMAND ${esbuild} ${web}/replay.js ${web}/report.js --bundle --minify
            --format=iife --target=es2020 --legal-comments=eof --log-level=warning --outdir=${out}
            "--entry-names=[name].bundle"
    COMMAND ${CMAKE_COMMAND} "-DFILES=${out}/replay.bundle.js|${out}/report.bundle.js" -P
            ${CMAKE_CURRENT_SOURCE_DIR}/check_bundle.cmake
    DEPENDS ${web_js} ${PROJECT_SOURCE_DIR}/package-lock.json ${CMAKE_CURRENT_SOURCE_DIR}/check_bundle.cmake
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "esbuild: the replay page's JavaScript with three.js"
    VERBATIM)
  set(APFSIM_VIEWER_PAGE ${web}/page.html)
  set(APFSIM_VIEWER_CSS ${web}/viewer.css)
  set(APFSIM_VIEWER_REPLAY_JS ${out}/replay.bundle.js)
  set(APFSIM_VIEWER_REPORT_JS ${out}/report.bundle.js)
  configure_file(assets.S.in ${CMAKE_CURRENT_BINARY_DIR}/assets.S @ONLY)
  set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/assets.S PROPERTIES
    OBJECT_DEPENDS "${out}/replay.bundle.js;${out}/report.bundle.js;${web}/page.html;${web}/viewer.css")
  target_sources(apfsim_viewer PRIVATE assets_embedded.cpp ${CMAKE_CURRENT_BINARY_DIR}/assets.S ${bundles})
else()
  target_sources(apfsim_viewer PRIVATE assets_none.cpp)
endif()
