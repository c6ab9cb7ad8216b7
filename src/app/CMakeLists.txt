# The apfsim command line. The run loop and outputs live in a library so the
# integration tests drive exactly what the executable runs.
add_library(apfsim_app STATIC
  batch_jobs.cpp batch_queue.cpp batch_merge.cpp batch_report.cpp batch_runner.cpp cli.cpp commands.cpp commands_batch.cpp
  commands_flight.cpp commands_view.cpp commands_world.cpp files.cpp flight.cpp flight_io.cpp flight_names.cpp flight_stack.cpp json_io.cpp log_file.cpp output_json.cpp
  moving_view.cpp report.cpp reproduce.cpp replay.cpp run_dir.cpp run_dir_read.cpp run_metrics.cpp run_series.cpp sensing.cpp summary_json.cpp)
# `apfsim reproduce` finds the paper's scenario files here by default.
target_compile_definitions(apfsim_app PRIVATE APFSIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(apfsim_app PUBLIC
  apfsim_scenario apfsim_planning apfsim_control apfsim_perception apfsim_lidar apfsim_sim apfsim_render apfsim_viewer)
# json_io.hpp (nlohmann-json) is part of the library's interface
# (summary_json.hpp). The command line (cli.cpp, commands*.cpp) parses with
# CLI11 (header-only); fmt formats numbers and messages. Neither shows in the
# headers other targets include (app/commands.hpp is CLI11-free).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
target_link_libraries(apfsim_app PUBLIC nlohmann_json::nlohmann_json PRIVATE CLI11::CLI11 fmt::fmt)
target_compile_options(apfsim_app PRIVATE ${APFSIM_WARNINGS})

add_executable(apfsim main.cpp)
target_link_libraries(apfsim PRIVATE apfsim_app)
target_compile_definitions(apfsim PRIVATE APFSIM_VERSION="${PROJECT_VERSION}")
# build/apfsim: the path tools/run.sh and the README use.
set_target_properties(apfsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(apfsim PRIVATE ${APFSIM_WARNINGS})
