walkex_library(walkex_can
  SOURCES
    src/can_interface.cpp
    src/candump_log.cpp
    src/ecu_emulator.cpp
    src/fault_injection.cpp
    src/codec.cpp
    src/inprocess_bus.cpp
    src/crc8.cpp
    src/message_set.cpp
  PUBLIC_DEPS walkex_interface walkex_model)
add_library(walkex::can ALIAS walkex_can)
