// Bus load of classic CAN: the worst-case length of a frame with bit stuffing, and the share of
// a bus that a periodic set of frames takes. Used to refuse rates the bus cannot carry (the
// drive bus's cycle, the robot bus's telemetry).
#pragma once
#include <cstdint>

namespace jtf::can {

// Worst-case bits of one CAN 2.0A (11-bit id) data frame of n data bytes, with the worst-case
// stuff bits and the 3-bit interframe space: 8n + 47 + floor((34 + 8n - 1) / 4) (Davis, Burns,
// Bril, Lukkien: "Controller Area Network (CAN) schedulability analysis: refuted, revisited and
// revised", 2007, eq. 1 with g = 34). 55 bits for n = 0, 135 for n = 8.
constexpr int can_frame_worst_bits(int data_bytes) {
  return 8 * data_bytes + 47 + (34 + 8 * data_bytes - 1) / 4;
}

// The highest share of a bus a periodic load may take: the rest is left for bring-up SDOs,
// NMT, heartbeats, error frames and retransmissions.
inline constexpr double kMaxBusLoad = 0.8;

struct BusLoad {
  double load = 0.0;         // bits per second / bitrate
  double max_rate_Hz = 0.0;  // the highest rate of the same frames within kMaxBusLoad
};

// `bits_per_cycle` sent `rate_Hz` times a second on a bus of `bitrate_bps`.
constexpr BusLoad bus_load(int bits_per_cycle, double rate_Hz, double bitrate_bps) {
  BusLoad l;
  l.load = bits_per_cycle * rate_Hz / bitrate_bps;
  l.max_rate_Hz = kMaxBusLoad * bitrate_bps / bits_per_cycle;
  return l;
}

}  // namespace jtf::can
