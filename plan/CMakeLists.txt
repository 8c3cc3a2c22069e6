walkex_library(walkex_plan
  SOURCES
    src/nlp/problem.cpp
    src/nlp/ipopt_solver.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::IPOPT)
add_library(walkex::plan ALIAS walkex_plan)
