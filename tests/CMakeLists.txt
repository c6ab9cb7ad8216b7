# One folder per layer; each defines its own test executables (registered
# with gtest_discover_tests) and its Google Benchmark targets (bench_*).
include(GoogleTest)
# support/: helpers shared by the test folders (scratch directories).
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
foreach(layer core planning control lidar perception sim render scenario app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
