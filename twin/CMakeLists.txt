# The digital twin; the only library that sees Bullet (PRIVATE: no bt type in its headers).
walkex_library(walkex_twin
  SOURCES
    src/hydraulic_actuators.cpp
    src/simulation.cpp
    src/twin_interface.cpp
    src/twin_machine.cpp
    src/wheel_soil_contact.cpp
  PUBLIC_DEPS walkex_model walkex_interface walkex_terrain Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::BULLET)
add_library(walkex::twin ALIAS walkex_twin)
add_subdirectory(render)
