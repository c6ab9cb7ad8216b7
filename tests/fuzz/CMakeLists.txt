# libFuzzer target for the scenario loader: built only with clang and
# -DAPFSIM_FUZZ=ON (the top-level CMakeLists adds this directory then).
# tools/fuzz.sh configures a separate build dir that also compiles the
# libraries with -fsanitize=fuzzer-no-link,address,undefined, so the fuzzer
# sees the loader's coverage; builds without those flags still link and run.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "APFSIM_FUZZ=ON needs clang (CC=clang CXX=clang++); fuzz_scenario is not built")
  return()
endif()

set(APFSIM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE apfsim_scenario)
target_compile_definitions(fuzz_scenario PRIVATE APFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(fuzz_scenario PRIVATE ${APFSIM_FUZZ_FLAGS} ${APFSIM_WARNINGS})
target_link_options(fuzz_scenario PRIVATE ${APFSIM_FUZZ_FLAGS})
