find_package(GTest REQUIRED)
include(GoogleTest)

add_library(walkex_test_support STATIC support/ipopt_qp.cpp)
target_include_directories(walkex_test_support PUBLIC support)
target_link_libraries(walkex_test_support PUBLIC Eigen3::Eigen PkgConfig::IPOPT)

add_executable(walkex_tests
  unit/can/bus_test.cpp
  unit/can/dbc_test.cpp
  unit/common/preconditions_test.cpp
  unit/common/config_test.cpp
  unit/can/codec_test.cpp
  unit/can/transport_test.cpp
  unit/control/hqp/dense_qp_test.cpp
  unit/control/hqp/hierarchical_qp_test.cpp
  unit/control/controller_config_test.cpp
  unit/control/reference/reference_clock_test.cpp
  unit/control/steering_compensation_test.cpp
  unit/control/ground_normal_test.cpp
  unit/control/reference/levelling_test.cpp
  unit/control/reference/long_reference_test.cpp
  unit/control/estimation/residuals_test.cpp
  unit/control/estimation/two_state_filter_test.cpp
  unit/control/estimation/tsif_estimator_test.cpp
  unit/control/wbc/wbc_test.cpp
  unit/control/actuation/flow_compensation_test.cpp
  integration/wbc_scenarios_test.cpp
  unit/harness/config_cli_test.cpp
  unit/harness/field_parts_test.cpp
  unit/harness/model_info_test.cpp
  unit/harness/sweep_test.cpp
  unit/harness/twin_variation_test.cpp
  unit/harness/exit_codes_test.cpp
  unit/harness/run_outputs_test.cpp
  unit/harness/duration_histogram_test.cpp
  unit/harness/can_replay_test.cpp
  unit/harness/render_command_test.cpp
  integration/sweep_cli_test.cpp
  unit/plan/nlp_test.cpp
  unit/plan/local_qp_test.cpp
  unit/plan/normal_equations_test.cpp
  unit/plan/plan_kinematics_test.cpp
  unit/plan/planner_test.cpp
  unit/plan/costs_test.cpp
  unit/plan/planner_config_test.cpp
  unit/plan/self_collision_test.cpp
  unit/plan/body_clearance_test.cpp
  unit/plan/sample_hessian_test.cpp
  unit/plan/closed_form_hessian_test.cpp
  unit/plan/self_collision_constraint_test.cpp
  unit/model/bullet_oracle_test.cpp
  unit/model/dynamics_test.cpp
  unit/model/kinematics_test.cpp
  unit/model/load_test.cpp
  unit/model/sensor_config_test.cpp
  unit/model/so3_test.cpp
  unit/terrain/export_test.cpp
  unit/terrain/generate_test.cpp
  unit/terrain/height_field_test.cpp
  unit/terrain/terrain_spec_test.cpp
  unit/twin/hydraulic_actuators_test.cpp
  unit/twin/simulation_test.cpp
  unit/twin/twin_interface_test.cpp
  unit/twin/wheel_soil_contact_test.cpp
  unit/render/renderer_test.cpp
)
target_link_libraries(walkex_tests PRIVATE
  walkex::model walkex::control walkex::terrain walkex::twin walkex::can walkex::harness walkex::plan walkex::render walkex_test_support PkgConfig::PNG
  GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json yaml-cpp
  urdfdom::urdfdom_model PkgConfig::BULLET)
target_compile_definitions(walkex_tests PRIVATE WALKEX_CLI="$<TARGET_FILE:walkex>"
  WALKEX_ASSETS_DIR="${WALKEX_ASSETS_DIR}" WALKEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(walkex_tests walkex)
gtest_discover_tests(walkex_tests DISCOVERY_TIMEOUT 60)

# Links the checked builds (asserts on, Eigen's malloc guard live) and counts every malloc.
add_executable(walkex_noalloc_test
  support/allocation_counter.cpp
  unit/control/hqp/no_allocation_test.cpp
  unit/control/estimation/no_allocation_test.cpp
  unit/control/wbc/no_allocation_test.cpp
  unit/model/no_allocation_test.cpp)
target_include_directories(walkex_noalloc_test PRIVATE support)
target_link_libraries(walkex_noalloc_test PRIVATE
  walkex_model_checked walkex_interface_checked walkex_control_checked GTest::gtest_main)
gtest_discover_tests(walkex_noalloc_test DISCOVERY_TIMEOUT 60)

# The field runner's control loop (the real libraries, every malloc counted).
add_executable(walkex_field_noalloc_test support/allocation_counter.cpp unit/harness/field_loop_no_allocation_test.cpp)
target_include_directories(walkex_field_noalloc_test PRIVATE support)
target_link_libraries(walkex_field_noalloc_test PRIVATE walkex::harness GTest::gtest_main)
gtest_discover_tests(walkex_field_noalloc_test DISCOVERY_TIMEOUT 60)

# Two processes in real time (walkex ecu-sim + walkex field over loopback UDP): one at a time, so
# that their timing is the machine's and not a neighbouring test's.
add_executable(walkex_field_tests integration/field_rehearsal_test.cpp)
target_include_directories(walkex_field_tests PRIVATE support)
target_link_libraries(walkex_field_tests PRIVATE walkex::harness walkex::plan GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json)
target_compile_definitions(walkex_field_tests PRIVATE WALKEX_CLI="$<TARGET_FILE:walkex>" WALKEX_ASSETS_DIR="${WALKEX_ASSETS_DIR}")
add_dependencies(walkex_field_tests walkex)
gtest_discover_tests(walkex_field_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)

# The log ring between the field loop and its logging thread, under ThreadSanitizer (its own
# executable: TSan cannot share a process with the other sanitizers, so not in the asan preset).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_executable(walkex_spsc_ring_tsan tsan/spsc_ring_tsan.cpp)
  target_include_directories(walkex_spsc_ring_tsan PRIVATE ${CMAKE_SOURCE_DIR}/harness/include)
  target_compile_options(walkex_spsc_ring_tsan PRIVATE -fsanitize=thread -O1 -g)
  target_link_options(walkex_spsc_ring_tsan PRIVATE -fsanitize=thread)
  add_test(NAME harness.spsc_ring_tsan COMMAND walkex_spsc_ring_tsan)
endif()

# The asset must pass urdfdom's own checker.
add_test(NAME assets.check_urdf COMMAND check_urdf ${WALKEX_ASSETS_DIR}/heap/heap.urdf)

# The committed URDF must be what the generator makes from its table and machine.yaml.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME assets.urdf_is_generated
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_generated_urdf.py
            ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/heap.generated.urdf)
  set_tests_properties(assets.urdf_is_generated PROPERTIES SKIP_RETURN_CODE 77)
endif()

# What the docs cite as a figure's source (tests, benchmarks, files, scenarios) must exist.
if(Python3_FOUND)
  add_test(NAME docs.references
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-doc-references ${CMAKE_SOURCE_DIR})
endif()

# The CAN decoders under libFuzzer (clang) for 60 s: no crash, no sanitizer report.
add_test(NAME can.fuzz_decoder
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz 60)
# COST: the longest tests start first, beside each other, not at the end alone.
set_tests_properties(can.fuzz_decoder PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 COST 1000)
# The files a user writes (machine.yaml, sensors.yaml, controller.yaml, planner.yaml, scenarios,
# terrain specs, the URDF) the same way, and the plan files read back (plan.csv, plan_nodes.json,
# plan.json with its plan.csv).
add_test(NAME config.fuzz_files
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz 60 config)
set_tests_properties(config.fuzz_files PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 COST 1000)
add_test(NAME plan.fuzz_files
  COMMAND ${CMAKE_COMMAND} -E env WALKEX=$<TARGET_FILE:walkex>
    ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz 60 plan)
set_tests_properties(plan.fuzz_files PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 COST 1000)

# `cmake --install` into a temporary prefix: the installed binary finds its assets beside itself.
add_test(NAME install.relocatable COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install.relocatable PROPERTIES TIMEOUT 120)

# `walkex sweep submit --slurm` on a one-node Slurm cluster the test starts itself (munge,
# slurmctld, slurmd on localhost); skipped (exit 77) where it cannot start one.
add_test(NAME sweep.slurm_one_node COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:walkex> ${WALKEX_ASSETS_DIR}/sweeps/smoke.yaml)
set_tests_properties(sweep.slurm_one_node PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The HTML reports in headless Chromium: no console message, every image decoded.
add_test(NAME report.chromium COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.sh $<TARGET_FILE:walkex> ${WALKEX_ASSETS_DIR})
set_tests_properties(report.chromium PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
