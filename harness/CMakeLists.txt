add_library(walkex_harness
  src/can_commands.cpp
  src/model_info.cpp
  src/output.cpp
  src/plan_command.cpp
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
  src/run_metrics.cpp
  src/scenario.cpp
  src/standing_start.cpp
  src/terrain_command.cpp
  src/twin_command.cpp
)
add_library(walkex::harness ALIAS walkex_harness)
target_include_directories(walkex_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(walkex_harness
  PUBLIC walkex::model walkex::terrain walkex::twin walkex::control walkex::can walkex::plan nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)

add_executable(walkex
  src/main.cpp
  src/cli/can_commands.cpp
  src/cli/config_keys_command.cpp
  src/cli/field_commands.cpp
  src/cli/scenario_commands.cpp
  src/cli/world_commands.cpp)
target_link_libraries(walkex PRIVATE walkex::harness walkex::model CLI11::CLI11)
