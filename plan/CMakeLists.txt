# FCL by its CMake config (target fcl; its .pc forces -std=c++11). Private: no FCL header leaves plan/src.
find_package(fcl REQUIRED)
walkex_library(walkex_plan
  SOURCES
    src/nlp/problem.cpp
    src/nlp/ipopt_solver.cpp
    src/nlp/hessian_check.cpp
    src/nlp/local_qp.cpp
    src/plan_kinematics.cpp
    src/collocation.cpp
    src/constraints.cpp
    src/costs.cpp
    src/planner.cpp
    src/planner_config.cpp
    src/plan_file.cpp
    src/self_collision.cpp
    src/sphere_cover.cpp
    src/self_collision_constraint.cpp
  PUBLIC_DEPS walkex_model walkex_interface walkex_terrain Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::IPOPT yaml-cpp fcl urdfdom::urdfdom_model)
add_library(walkex::plan ALIAS walkex_plan)
