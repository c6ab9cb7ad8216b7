add_library(apfsim_core INTERFACE)
target_include_directories(apfsim_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(apfsim_core INTERFACE Eigen3::Eigen)
target_compile_options(apfsim_core INTERFACE ${APFSIM_WARNINGS})
