// `walkex can-load [--rate HZ] [--bitrate BPS]` and `walkex can-table`: the message set's
// worst-case bus load per bus, and its table (docs/can.md).
#pragma once

#include <string>

namespace walkex::harness {

std::string canLoadText(double control_rate_hz, double bitrate);
std::string canTableText();

}  // namespace walkex::harness
