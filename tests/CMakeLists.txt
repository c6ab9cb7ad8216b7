# One folder per layer; each defines its own test executables (registered
# with gtest_discover_tests) and its Google Benchmark targets (bench_*).
include(GoogleTest)
# support/: helpers shared by the test folders (scratch directories).
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
foreach(layer core planning control lidar perception sim render viewer scenario app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# The Python module's suite (tests/python, pytest) and its examples.
if(APFSIM_PYTHON)
  add_subdirectory(python)
endif()

# The README's Slurm job array on a private single-node Slurm
# (tools/slurm_test.sh); skipped where slurm-wlm or munge is not installed,
# and left out of the sanitizer build (tools/test.sh --sanitize), whose
# flights are ~10x slower and add nothing to what it checks.
if(NOT APFSIM_SANITIZE)
  add_test(NAME Slurm.JobArrayOfTheReadmeMergesToTheUnshardedReport
           COMMAND bash ${PROJECT_SOURCE_DIR}/tools/slurm_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(Slurm.JobArrayOfTheReadmeMergesToTheUnshardedReport PROPERTIES
                       LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# The replay pages in headless Chromium (tests/browser/run.sh): skipped
# where Chromium or node_modules/ is missing; not in the sanitizer build
# (it checks the pages, which the sanitized binary writes the same).
if(APFSIM_VIEWER AND NOT APFSIM_SANITIZE)
  add_test(NAME Browser.ReplayPagesInHeadlessChromium
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/browser/run.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(Browser.ReplayPagesInHeadlessChromium PROPERTIES
                       LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
