find_package(PkgConfig REQUIRED)
# GLOBAL: the LiDAR tests build Bullet worlds of their own (tests/lidar).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET GLOBAL bullet)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(assimp REQUIRED)

# Exact clearance, the distance from a point to the world's shapes: pure
# Eigen geometry, usable without Bullet.
add_library(apfsim_clearance STATIC clearance.cpp)
target_link_libraries(apfsim_clearance PUBLIC apfsim_core)
target_compile_options(apfsim_clearance PRIVATE ${APFSIM_WARNINGS})

# Static world geometry in Bullet and mesh loading: shared by the physics
# world and the LiDAR. The headers only forward-declare Bullet's types, so
# Bullet is linked privately here and by every target whose sources use it.
add_library(apfsim_sim_geometry STATIC bullet_geometry.cpp mesh_loader.cpp)
target_link_libraries(apfsim_sim_geometry PUBLIC apfsim_core apfsim_clearance PRIVATE PkgConfig::BULLET assimp::assimp)
target_compile_options(apfsim_sim_geometry PRIVATE ${APFSIM_WARNINGS})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lidar/CMakeLists.txt)
  add_subdirectory(lidar)
endif()

# The vehicle (URDF + rotor constants) and the physics world.
add_library(apfsim_sim STATIC vehicle_model.cpp physics_world.cpp)
target_link_libraries(apfsim_sim PUBLIC apfsim_sim_geometry PRIVATE PkgConfig::BULLET PkgConfig::URDFDOM)
target_compile_definitions(apfsim_sim PRIVATE APFSIM_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
target_compile_options(apfsim_sim PRIVATE ${APFSIM_WARNINGS})
