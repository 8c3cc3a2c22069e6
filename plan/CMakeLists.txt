walkex_library(walkex_plan
  SOURCES
    src/nlp/problem.cpp
    src/nlp/ipopt_solver.cpp
    src/plan_kinematics.cpp
    src/collocation.cpp
    src/constraints.cpp
    src/costs.cpp
    src/planner.cpp
    src/planner_config.cpp
    src/plan_file.cpp
  PUBLIC_DEPS walkex_model walkex_interface walkex_terrain Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::IPOPT yaml-cpp)
add_library(walkex::plan ALIAS walkex_plan)
