walkex_library(walkex_plan
  SOURCES
    src/nlp/problem.cpp
    src/nlp/ipopt_solver.cpp
    src/plan_kinematics.cpp
  PUBLIC_DEPS walkex_model walkex_interface Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::IPOPT)
add_library(walkex::plan ALIAS walkex_plan)
