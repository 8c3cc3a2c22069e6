walkex_library(walkex_interface
  SOURCES src/robot_interface.cpp
  PUBLIC_DEPS walkex_model Eigen3::Eigen)
add_library(walkex::interface ALIAS walkex_interface)
