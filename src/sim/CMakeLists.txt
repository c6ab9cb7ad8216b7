find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)

# Static world geometry in Bullet and mesh loading: shared by the physics
# world and the LiDAR.
add_library(apfsim_sim_geometry STATIC bullet_geometry.cpp mesh_loader.cpp clearance.cpp)
target_link_libraries(apfsim_sim_geometry PUBLIC apfsim_core PkgConfig::BULLET PRIVATE assimp::assimp)
target_compile_options(apfsim_sim_geometry PRIVATE ${APFSIM_WARNINGS})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lidar/CMakeLists.txt)
  add_subdirectory(lidar)
endif()

# The vehicle (URDF + rotor constants) and the physics world.
add_library(apfsim_sim STATIC vehicle_model.cpp physics_world.cpp)
target_link_libraries(apfsim_sim PUBLIC apfsim_sim_geometry PRIVATE PkgConfig::URDFDOM yaml-cpp)
target_compile_definitions(apfsim_sim PRIVATE APFSIM_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
target_compile_options(apfsim_sim PRIVATE ${APFSIM_WARNINGS})
