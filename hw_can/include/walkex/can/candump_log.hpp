// CAN traffic in can-utils' `candump -l` format, one frame a line:
//   (1700000000.010000) can0 123#0102030405060708
// standard ids as 3 hex digits, extended as 8; the bus number becomes the interface name
// (`<prefix><bus>`). can-utils' log2asc and python3-can's reader read it (tested).
#pragma once

#include <string>

#include "walkex/can/frame.hpp"

namespace walkex::can {

/// A frame's line, its stamp + `epoch_offset` as candump's seconds since the epoch: log2asc
/// dates the log by them and prints its date banner again for every frame until the seconds are
/// non-zero, so a log whose stamps start at 0 (a simulation) or at the boot (CLOCK_MONOTONIC)
/// reads as a 1970 one. epochOffset() gives the offset.
std::string candumpLine(const Frame& f, const std::string& interface_prefix = "can",
                        double epoch_offset = 0.0);
/// The wall clock now minus `clock_now` (the frames' own clock read at the same moment): what
/// turns that clock's stamps into epoch seconds, as candump's own -l logs carry.
double epochOffset(double clock_now);
/// Parses one line; false (and `error` says why) when it is not a candump line: a timestamp that
/// is not a finite number ≥ 0, an id that is not 3 (11-bit, ≤ 0x7FF) or 8 (29-bit) hex digits,
/// data that is not 0–8 hex pairs, a CAN FD frame, a bus number above 255. Remote requests
/// (`123#R`, `123#R4`) and error frames (8-digit ids with 0x20000000 set) are frames, marked.
bool parseCandumpLine(const std::string& line, Frame& out, std::string* error = nullptr);

}  // namespace walkex::can
