// Bad input to a host tool: a missing column, NaN, too few samples, an unstable H, an improper
// weight... `jtf` prints "error: <what>" and exits with 2, having written nothing.
#pragma once
#include <stdexcept>

namespace jtf::tools {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace jtf::tools
