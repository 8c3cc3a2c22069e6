# version.cpp: the git commit, regenerated at every build (written only when it changed).
set(WALKEX_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
add_custom_target(walkex_version
  BYPRODUCTS ${WALKEX_VERSION_CPP}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${WALKEX_VERSION_CPP}
    -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=$<CONFIG>
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    -P ${CMAKE_SOURCE_DIR}/cmake/WalkexVersion.cmake
  COMMENT "walkex version: the source tree's git commit")

find_package(Boost 1.74 REQUIRED)  # Boost.Math (header-only): the sweep's distributions and tests

add_library(walkex_harness
  ${WALKEX_VERSION_CPP}
  src/provenance.cpp
  src/sweep/compare.cpp
  src/sweep/merge.cpp
  src/sweep/process_pool.cpp
  src/sweep/results.cpp
  src/sweep/sample.cpp
  src/sweep/slurm.cpp
  src/sweep/sweep_command.cpp
  src/sweep/sweep_spec.cpp
  src/can_commands.cpp
  src/model_info.cpp
  src/output.cpp
  src/staged_output.cpp
  src/streamed_file.cpp
  src/plan_command.cpp
  src/saved_plan.cpp
  src/run_command.cpp
  src/estimator_metrics.cpp
  src/field/bus_spec.cpp
  src/field/ecu_sim.cpp
  src/field/field_command.cpp
  src/field/field_logger.cpp
  src/field/field_loop.cpp
  src/field/preflight.cpp
  src/field/realtime.cpp
  src/field/rehearsal_report.cpp
  src/field/stop_signals.cpp
  src/loop/closed_loop.cpp
  src/loop/log_schema.cpp
  src/loop/state_sources.cpp
  src/loop/world.cpp
  src/run/bus_rig.cpp
  src/run/run_inputs.cpp
  src/run/run_log.cpp
  src/run/log_reader.cpp
  src/report/report_command.cpp
  src/pass_limit.cpp
  src/run/fault_schedule.cpp
  src/run_metrics.cpp
  src/scenario.cpp
  src/scenario_reference.cpp
  src/standing_start.cpp
  src/plot_command.cpp
  src/render_command.cpp
  src/terrain_command.cpp
  src/twin_command.cpp
)
add_dependencies(walkex_harness walkex_version)
add_library(walkex::harness ALIAS walkex_harness)
target_include_directories(walkex_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(walkex_harness
  PUBLIC walkex::model walkex::terrain walkex::twin walkex::control walkex::can walkex::plan nlohmann_json::nlohmann_json
  PRIVATE walkex::render yaml-cpp Boost::headers)

add_executable(walkex
  src/main.cpp
  src/cli/can_commands.cpp
  src/cli/config_keys_command.cpp
  src/cli/field_commands.cpp
  src/cli/scenario_commands.cpp
  src/cli/sweep_commands.cpp
  src/cli/value_checks.cpp
  src/cli/world_commands.cpp)
target_link_libraries(walkex PRIVATE walkex::harness walkex::model CLI11::CLI11)
