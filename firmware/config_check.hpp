// Validation of a ServoConfig. A rejected configuration names the offending key
// (e.g. "pid.kp") and says why; nothing is put in force.
#pragma once
#include "firmware/biquad.hpp"
#include "firmware/config.hpp"

namespace jtf {

struct ConfigStatus {
  bool ok = true;
  const char* key = "";      // dotted key of the first bad value, "" when ok
  const char* message = "";  // why it is bad, "" when ok
};

// Checks every field; on success designs Q(s) at the servo rate into `q_filter_out`
// (unchanged on failure).
ConfigStatus check_servo_config(const ServoConfig& config, BiquadCascade& q_filter_out);

}  // namespace jtf
