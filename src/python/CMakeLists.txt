# The Python module: build/python/apfsim/ holds the package (__init__.py,
# copied) and its C++ half (_apfsim, pybind11). Built against Debian's own
# interpreter (APFSIM_PYTHON_EXECUTABLE, /usr/bin/python3 by default), not
# whichever python3 comes first on PATH.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${APFSIM_PYTHON_EXECUTABLE})
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(APFSIM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/apfsim)
pybind11_add_module(_apfsim MODULE module.cpp py_method.cpp)
target_link_libraries(_apfsim PRIVATE apfsim_app)
target_include_directories(_apfsim PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(_apfsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${APFSIM_PYTHON_DIR})
target_compile_options(_apfsim PRIVATE ${APFSIM_WARNINGS})
configure_file(apfsim/__init__.py ${APFSIM_PYTHON_DIR}/__init__.py COPYONLY)
