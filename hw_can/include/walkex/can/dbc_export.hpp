// The message set as a DBC file (Vector's CAN database format), one per bus, so that SavvyCAN,
// cantools, canmatrix or a Vector tool decode our buses: every message with its id, length,
// sender, cycle time and signals (little-endian, signed, value = raw · scale + offset), and the
// alive counter and CRC-8 of protected frames. Names become identifiers ("LF_HFE.torque" →
// LF_HFE_torque). A test reads it back with python3-canmatrix and decodes our codec's frames.
#pragma once

#include <string>

#include "walkex/can/message_set.hpp"

namespace walkex::can {

/// Nodes: CONTROLLER (the stack) and MACHINE (the ECUs). Throws std::invalid_argument for a bus
/// the set has no message on.
std::string dbcText(const MessageSet& set, int bus);

}  // namespace walkex::can
