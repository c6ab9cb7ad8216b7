# Simulated LiDAR: scan pattern, Bullet (reference) and Embree (fast) ray
# casters, the Lidar scan model and a PCD writer.
find_package(embree 3 REQUIRED)

add_library(apfsim_lidar STATIC
  scan_pattern.cpp
  bullet_ray_caster.cpp
  embree_ray_caster.cpp
  embree_analytic.cpp
  embree_rays.cpp
  lidar.cpp
  pcd_reader.cpp
  pcd_writer.cpp)
target_link_libraries(apfsim_lidar PUBLIC apfsim_sim_geometry PRIVATE PkgConfig::BULLET embree)
target_compile_options(apfsim_lidar PRIVATE ${APFSIM_WARNINGS})
