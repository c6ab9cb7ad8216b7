# Perception: obstacle clustering (paper Sec. III-D). The public header has no
# PCL types; PCL (the reference back end) is linked privately and only
# pcl_clustering.cpp includes PCL headers.
#
# Debian's VTK config, pulled in by PCLConfig, names MPI::MPI_C: find MPI (C
# language enabled by the top-level project) before PCL.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common search kdtree segmentation)

add_library(apfsim_perception STATIC clustering.cpp pcl_clustering.cpp tracking.cpp)
# Only the component targets we use (PCL_LIBRARIES would drag in all of VTK).
target_link_libraries(apfsim_perception PUBLIC apfsim_core
  PRIVATE pcl_segmentation pcl_search pcl_kdtree pcl_common FLANN::FLANN)
target_compile_options(apfsim_perception PRIVATE ${APFSIM_WARNINGS})
# Exact float semantics of the distance test (must match FLANN bit for bit).
set_source_files_properties(clustering.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
