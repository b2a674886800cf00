// The node's configuration as a byte record, for a store that keeps bytes (the board's parameter
// store in flash, hal/stm32f405/param_store.hpp). What it holds is what the robot bus can change:
// every writable parameter of the protocol table (kParams; q.commit aside) and the Q in force
// (q.count, q.gain and every coefficient, from the servo's committed cascade). Layout,
// little-endian:
//   u16 format (kSavedParamsFormat), u16 entry count, then per entry u16 index + f32 value.
// Loading replays the entries through joint_node_write_param (the ranges and checks of a write
// over the bus), then commits the Q (its stability and peak-gain check), on copies of the servo
// and the node: all or nothing, so a corrupt or out-of-range record changes nothing and says
// which entry it refused.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/can/joint_node.hpp"
#include "firmware/can/parameters.hpp"

namespace jtf::can {

inline constexpr std::uint16_t kSavedParamsFormat = 1;
inline constexpr std::size_t kSavedParamsHeaderBytes = 4;
inline constexpr std::size_t kSavedParamsEntryBytes = 6;
// Every table parameter plus the Q coefficients: the most entries a record can hold.
inline constexpr std::size_t kSavedParamsMaxEntries =
    static_cast<std::size_t>(kParamCount) +
    static_cast<std::size_t>(kMaxBiquads) * static_cast<std::size_t>(kQCoefficientsPerSection);
inline constexpr std::size_t kSavedParamsMaxBytes =
    kSavedParamsHeaderBytes + kSavedParamsEntryBytes * kSavedParamsMaxEntries;

// Writes the record into `out`; returns its length, or 0 when `out` is shorter than
// kSavedParamsMaxBytes (nothing written then).
std::size_t saved_params_encode(const JointNode& node, const Servo& servo,
                                std::span<std::uint8_t> out);

enum class SavedParamsStatus : std::uint8_t {
  kOk,
  kTooShort,     // shorter than its header, or than its entry count says
  kWrongFormat,  // another format number
  kTooMany,      // more entries than any record holds
  kRefused,      // an entry refused by the write's checks (entry, param, param_status say which)
  kQRefused,     // the Q does not pass the commit's stability / peak-gain check
};

struct SavedParamsResult {
  SavedParamsStatus status = SavedParamsStatus::kOk;
  std::size_t entry = 0;                        // kRefused: the entry's position
  Param param = Param::kPidKp;                  // kRefused: its parameter
  ParamStatus param_status = ParamStatus::kOk;  // kRefused: what the write answered
};

// Applies the record (all or nothing, see above). Bounded: at most kSavedParamsMaxEntries writes.
SavedParamsResult saved_params_apply(JointNode& node, Servo& servo,
                                     std::span<const std::uint8_t> record);

const char* to_string(SavedParamsStatus status);

}  // namespace jtf::can
