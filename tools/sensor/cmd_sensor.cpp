// In progress: registers no subcommand yet.
#include "tools/jtf/commands.hpp"

namespace jtf::tools {
void add_sensor_command(CLI::App&, Action&) {}
}  // namespace jtf::tools
