add_subdirectory(model)
add_subdirectory(interface)

walkex_library(walkex_control CHECKED
  SOURCES
    src/hqp/dense_qp.cpp
    src/hqp/hierarchical_qp.cpp
  PUBLIC_DEPS Eigen3::Eigen)
add_library(walkex::control ALIAS walkex_control)
