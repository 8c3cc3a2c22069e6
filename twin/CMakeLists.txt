# The digital twin. Bullet enters with the multibody builder; the actuator and soil models here
# are plain C++ so that they can be tested alone.
walkex_library(walkex_twin
  SOURCES
    src/hydraulic_actuators.cpp
    src/wheel_soil_contact.cpp
  PUBLIC_DEPS walkex_model walkex_terrain Eigen3::Eigen)
add_library(walkex::twin ALIAS walkex_twin)
