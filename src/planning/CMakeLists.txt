# apfsim_planning: geometric path (C2 cubic spline), TOPP-RA time-optimal
# parameterisation and the APF forces of the paper. Depends on core only
# (Eigen). Layout follows toppra's C++ tree: one folder per concept.
add_library(apfsim_planning STATIC
  path/cubic_spline_path.cpp
  toppra/toppra.cpp
  toppra/trajectory.cpp
  apf/apf_forces.cpp
  apf/supervisor.cpp
  replan/replanner.cpp
  method/apf_method.cpp
  method/registry.cpp
)
target_link_libraries(apfsim_planning PUBLIC apfsim_core)
target_compile_options(apfsim_planning PRIVATE ${APFSIM_WARNINGS})
set_target_properties(apfsim_planning PROPERTIES POSITION_INDEPENDENT_CODE ON)
