# apfsim_control: QP solver, MPC tracker, PID cascade and mixer. Eigen only.
add_library(apfsim_control
  qp/dense_qp.cpp
  qp/row_extent_product.cpp
  mpc/chain_mpc.cpp
  mpc/mpc_tracker.cpp
  mpc/yaw_tracker.cpp
  pid/position_controller.cpp
  pid/attitude_controller.cpp
  pid/pid_cascade.cpp
  mixer/mixer.cpp
)
# ${CMAKE_CURRENT_SOURCE_DIR}/.. is src/, so both "core/..." and "control/..."
# includes resolve whatever the top-level project is.
target_include_directories(apfsim_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(apfsim_control PUBLIC apfsim_core Eigen3::Eigen)
target_compile_options(apfsim_control PRIVATE ${APFSIM_WARNINGS})
