# The Python suite (pytest, from python3-pytest), one ctest per file so
# that they run in parallel; the interpreter is the one the module is built
# for (APFSIM_PYTHON_EXECUTABLE). pytest's cache and temporary directories
# stay under the build tree.
set(APFSIM_PYTEST_ENV
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}"
    "APFSIM_BIN=$<TARGET_FILE:apfsim>"
    "MPLBACKEND=Agg")
foreach(suite api methods examples)
  add_test(NAME Python.${suite}
           COMMAND ${APFSIM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_BINARY_DIR}/pytest-${suite} ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Python.${suite} PROPERTIES ENVIRONMENT "${APFSIM_PYTEST_ENV}" LABELS python TIMEOUT 900)
endforeach()
