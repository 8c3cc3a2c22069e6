walkex_library(walkex_interface CHECKED
  SOURCES src/robot_interface.cpp src/reference.cpp
  PUBLIC_DEPS walkex_model Eigen3::Eigen)
add_library(walkex::interface ALIAS walkex_interface)
