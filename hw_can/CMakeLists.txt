walkex_library(walkex_can
  SOURCES
    src/codec.cpp
    src/crc8.cpp
    src/message_set.cpp
  PUBLIC_DEPS walkex_interface walkex_model)
add_library(walkex::can ALIAS walkex_can)
