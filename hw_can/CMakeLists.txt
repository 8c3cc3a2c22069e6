walkex_library(walkex_can
  SOURCES
    src/can_interface.cpp
    src/candump_log.cpp
    src/cannelloni.cpp
    src/ecu_emulator.cpp
    src/fault_injection.cpp
    src/codec.cpp
    src/inprocess_bus.cpp
    src/crc8.cpp
    src/message_set.cpp
    src/dbc_export.cpp
    src/socketcan.cpp
  PUBLIC_DEPS walkex_interface walkex_model
  PRIVATE_DEPS PkgConfig::SOCKETCAN)
add_library(walkex::can ALIAS walkex_can)
