cmake_minimum_required(VERSION 3.16)
project(apfsim VERSION 0.1.0 LANGUAGES C CXX ASM)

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
# The Python module (src/python -> build/python/apfsim). Not in sanitizer or
# fuzz builds: an instrumented extension needs the sanitizer runtime
# preloaded into the interpreter.
option(APFSIM_PYTHON "Build the Python module (build/python/apfsim)" ON)
# The replay pages (`apfsim view`, src/viewer): needs node and node_modules/
# (tools/setup.sh runs npm ci). OFF builds apfsim without them.
option(APFSIM_VIEWER "Build the browser replay viewer (apfsim view)" ON)
set(APFSIM_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built for and tested with")
if(APFSIM_SANITIZE OR APFSIM_FUZZ)
  set(APFSIM_PYTHON OFF)
endif()
if(APFSIM_PYTHON)
  # The static libraries go into the module's shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

set(APFSIM_WARNINGS -Wall -Wextra -Wpedantic -Wno-deprecated-copy)
# No fused multiply-add contraction anywhere: the functions built for
# several vector levels (core/simd.hpp, e.g. the Embree packets' fill) must
# give the baseline x86-64 build's results bit for bit, and AVX-512F carries
# its own FMA instructions.
add_compile_options(-ffp-contract=off)
if(APFSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Layers, arrows pointing one way:
#   core <- planning, control, perception, sim, render <- viewer, scenario <- app <- python
add_subdirectory(src/core)
add_subdirectory(src/planning)
add_subdirectory(src/control)
add_subdirectory(src/perception)
add_subdirectory(src/sim)
add_subdirectory(src/render)
add_subdirectory(src/viewer)
add_subdirectory(src/scenario)
add_subdirectory(src/app)
if(APFSIM_PYTHON)
  add_subdirectory(src/python)
endif()

if(APFSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(APFSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests)
endif()
