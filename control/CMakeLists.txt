add_subdirectory(model)
add_subdirectory(interface)

walkex_library(walkex_control CHECKED
  SOURCES
    src/hqp/dense_qp.cpp
    src/hqp/hierarchical_qp.cpp
    src/controller_config.cpp
    src/controller.cpp
    src/mixer.cpp
    src/wheel_speed_controller.cpp
    src/steering_compensation.cpp
    src/ground_normal.cpp
    src/ik/ik_controller.cpp
    src/wbc/contact_kinematics.cpp
    src/wbc/whole_body_controller.cpp
    src/estimation/residuals.cpp
    src/estimation/truth_estimator.cpp
    src/estimation/tsif_estimator.cpp
    src/estimation/two_state_filter.cpp
    src/reference/scripted_reference.cpp
    src/reference/reference_clock.cpp
  PUBLIC_DEPS walkex_interface walkex_model Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)
add_library(walkex::control ALIAS walkex_control)
