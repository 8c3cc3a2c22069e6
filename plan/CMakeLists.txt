# FCL by its CMake config (target fcl; its .pc forces -std=c++11). Private: no FCL header leaves plan/src.
find_package(fcl REQUIRED)
# CHOLMOD (libsuitesparse-dev): the Cholesky factorization of our normal-equations KKT solver.
# Debian 12's SuiteSparse 5.12 ships neither a CMake config nor a .pc file.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
walkex_library(walkex_plan
  SOURCES
    src/nlp/problem.cpp
    src/nlp/ipopt_solver.cpp
    src/nlp/hessian_check.cpp
    src/nlp/local_qp.cpp
    src/nlp/normal_equations.cpp
    src/plan_kinematics.cpp
    src/collocation.cpp
    src/constraints/base_clearance.cpp
    src/constraints/body_clearance.cpp
    src/constraints/joint_limits_along.cpp
    src/constraints/leg_frames.cpp
    src/constraints/self_collision.cpp
    src/constraints/shovel_speed.cpp
    src/constraints/support_polygon.cpp
    src/constraints/wheel_contact.cpp
    src/constraints/wheel_rolling.cpp
    src/costs/base_height_over_map.cpp
    src/costs/base_hold.cpp
    src/costs/rate_effort.cpp
    src/costs/smoothness.cpp
    src/costs/terminal_posture.cpp
    src/costs/wheel_speed_difference.cpp
    src/formulation.cpp
    src/planner.cpp
    src/planner_config.cpp
    src/planner_diagnostics.cpp
    src/plan_file.cpp
    src/self_collision.cpp
    src/sphere_cover.cpp
  PUBLIC_DEPS walkex_model walkex_interface walkex_terrain Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::IPOPT yaml-cpp fcl urdfdom::urdfdom_model)
# Loaded at first use (normal_equations.cpp says why), so not linked: its path is compiled in.
get_filename_component(CHOLMOD_LIBRARY_REAL "${CHOLMOD_LIBRARY}" REALPATH)
target_include_directories(walkex_plan PRIVATE ${CHOLMOD_INCLUDE_DIR})
set_source_files_properties(src/nlp/normal_equations.cpp PROPERTIES COMPILE_DEFINITIONS WALKEX_CHOLMOD_LIBRARY="${CHOLMOD_LIBRARY_REAL}")
target_link_libraries(walkex_plan PRIVATE ${CMAKE_DL_LIBS})
add_library(walkex::plan ALIAS walkex_plan)
