#include "firmware/cia402/cia402_state.hpp"

namespace jtf::cia402 {

const char* to_string(PowerState state) {
  switch (state) {
    case PowerState::kNotReadyToSwitchOn: return "not ready to switch on";
    case PowerState::kSwitchOnDisabled: return "switch on disabled";
    case PowerState::kReadyToSwitchOn: return "ready to switch on";
    case PowerState::kSwitchedOn: return "switched on";
    case PowerState::kOperationEnabled: return "operation enabled";
    case PowerState::kQuickStopActive: return "quick stop active";
    case PowerState::kFaultReactionActive: return "fault reaction active";
    case PowerState::kFault: return "fault";
  }
  return "?";
}

const char* to_string(DriveRequest request) {
  switch (request) {
    case DriveRequest::kOperationEnabled: return "operation enabled";
    case DriveRequest::kSwitchedOn: return "switched on";
    case DriveRequest::kQuickStop: return "quick stop";
    case DriveRequest::kVoltageDisabled: return "voltage disabled";
  }
  return "?";
}

PowerState decode_statusword(std::uint16_t sw) {
  const unsigned x4f = sw & 0x4Fu;  // bits 0-3 and 6
  const unsigned x6f = sw & 0x6Fu;  // bits 0-3, 5 and 6
  if (x4f == 0x08u) return PowerState::kFault;
  if (x4f == 0x0Fu) return PowerState::kFaultReactionActive;
  if (x4f == 0x40u) return PowerState::kSwitchOnDisabled;
  if (x4f == 0x00u) return PowerState::kNotReadyToSwitchOn;
  if (x6f == 0x21u) return PowerState::kReadyToSwitchOn;
  if (x6f == 0x23u) return PowerState::kSwitchedOn;
  if (x6f == 0x27u) return PowerState::kOperationEnabled;
  if (x6f == 0x07u) return PowerState::kQuickStopActive;
  return PowerState::kNotReadyToSwitchOn;
}

std::uint16_t controlword_for(PowerState state, DriveRequest request) {
  switch (request) {
    case DriveRequest::kVoltageDisabled: return kCwDisableVoltage;
    case DriveRequest::kQuickStop:
      // From operation enabled: T11 to quick stop active; elsewhere T7/T10 to switch on
      // disabled. The command is the same.
      return state == PowerState::kFault || state == PowerState::kFaultReactionActive
                 ? kCwDisableVoltage
                 : kCwQuickStop;
    case DriveRequest::kSwitchedOn:
    case DriveRequest::kOperationEnabled: {
      const bool enable = request == DriveRequest::kOperationEnabled;
      switch (state) {
        case PowerState::kSwitchOnDisabled: return kCwShutdown;  // T2
        case PowerState::kReadyToSwitchOn: return kCwSwitchOn;   // T3
        case PowerState::kSwitchedOn:                            // T4 or stay
        case PowerState::kOperationEnabled:                      // stay or T5
          return enable ? kCwEnableOperation : kCwSwitchOn;
        case PowerState::kQuickStopActive:  // T16 or T12
          return enable ? kCwEnableOperation : kCwDisableVoltage;
        case PowerState::kNotReadyToSwitchOn:   // T1 is the drive's own
        case PowerState::kFaultReactionActive:  // T14 is the drive's own
        case PowerState::kFault:                // needs a fault reset
          return kCwDisableVoltage;
      }
      break;
    }
  }
  return kCwDisableVoltage;
}

}  // namespace jtf::cia402
