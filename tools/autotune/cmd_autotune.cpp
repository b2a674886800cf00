// In progress: registers no subcommand yet.
#include "tools/jtf/commands.hpp"

namespace jtf::tools {
void add_autotune_command(CLI::App&, Action&) {}
}  // namespace jtf::tools
