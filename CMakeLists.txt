cmake_minimum_required(VERSION 3.16)
project(apfsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(APFSIM_BUILD_TESTS "Build unit tests and benchmarks" ON)
option(APFSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(APFSIM_FUZZ "Build the libFuzzer target fuzz_scenario (clang only; run tools/fuzz.sh)" OFF)

set(APFSIM_WARNINGS -Wall -Wextra -Wpedantic -Wno-deprecated-copy)
if(APFSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Layers, arrows pointing one way:
#   core <- planning, control, perception, sim, render <- scenario <- app
add_subdirectory(src/core)
add_subdirectory(src/planning)
add_subdirectory(src/control)
add_subdirectory(src/perception)
add_subdirectory(src/sim)
add_subdirectory(src/render)
add_subdirectory(src/scenario)
add_subdirectory(src/app)

if(APFSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(APFSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests)
endif()
