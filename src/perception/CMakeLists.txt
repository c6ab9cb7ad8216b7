# Perception: obstacle clustering (paper Sec. III-D). The public header has no
# PCL types; PCL (the reference back end) is linked privately and only
# pcl_clustering.cpp includes PCL headers.
#
# Debian's VTK config, pulled in by PCLConfig, names MPI::MPI_C: find MPI (C
# language enabled by the top-level project) before PCL.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common search kdtree segmentation)

add_library(apfsim_perception STATIC clustering.cpp pcl_module.cpp tracking.cpp)
target_link_libraries(apfsim_perception PUBLIC apfsim_core PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(apfsim_perception PRIVATE ${APFSIM_WARNINGS})
target_compile_definitions(apfsim_perception PRIVATE
  APFSIM_PCL_MODULE_BUILD_PATH="${CMAKE_BINARY_DIR}/libapfsim_pcl.so")

# The PCL back end is the module libapfsim_pcl.so beside apfsim, loaded on
# first use (internal/pcl_clustering.hpp). Only the component targets we use
# (PCL_LIBRARIES would drag in all of VTK).
add_library(apfsim_pcl MODULE pcl_clustering.cpp)
target_include_directories(apfsim_pcl PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(apfsim_pcl PRIVATE apfsim_core pcl_segmentation pcl_search pcl_kdtree pcl_common FLANN::FLANN)
target_compile_options(apfsim_pcl PRIVATE ${APFSIM_WARNINGS})
set_target_properties(apfsim_pcl PROPERTIES
  PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(apfsim_perception apfsim_pcl)
# Exact float semantics of the distance test (must match FLANN bit for bit).
set_source_files_properties(clustering.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
