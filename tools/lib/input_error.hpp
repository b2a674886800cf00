// The host tools' name for jtf::InputError (common/input_error.hpp).
#pragma once
#include "common/input_error.hpp"

namespace jtf::tools {

using jtf::InputError;

}  // namespace jtf::tools
