# Perception tests (clustering, PCL oracle on random clouds and simulated
# scans, PCD round trip through PCL) and the LiDAR + clustering benchmarks.
find_package(MPI COMPONENTS C)  # before PCL: Debian's VTK config names MPI::MPI_C
find_package(PCL 1.10 REQUIRED COMPONENTS common io)

add_executable(perception_tests clustering_test.cpp oracle_test.cpp pcd_test.cpp tracking_test.cpp)
# ../lidar/test_worlds.hpp builds Bullet worlds for the reference caster.
target_link_libraries(perception_tests PRIVATE apfsim_perception apfsim_lidar PkgConfig::BULLET GTest::gtest_main)
target_compile_options(perception_tests PRIVATE ${APFSIM_WARNINGS})
# Only pcd_test.cpp includes PCL headers (pcl::io::loadPCDFile).
target_link_libraries(perception_tests PRIVATE pcl_io pcl_common)
gtest_discover_tests(perception_tests DISCOVERY_TIMEOUT 60)

add_executable(bench_perception bench_perception.cpp)
target_link_libraries(bench_perception PRIVATE apfsim_perception apfsim_lidar PkgConfig::BULLET benchmark::benchmark)
target_compile_options(bench_perception PRIVATE ${APFSIM_WARNINGS})
