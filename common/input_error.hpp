// Bad input to a host program: a config key with a wrong value, a corrupt file, a missing CSV
// column, an unstable H... The message starts with what was wrong, e.g. "servo.pid.kp: must be
// finite and >= 0"; `jtf` and `jointd` print "error: <message>" and exit with 2, having changed
// and written nothing. Host code only (the core reports errors as status values).
#pragma once
#include <stdexcept>

namespace jtf {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace jtf
