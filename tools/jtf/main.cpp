// jtf: the host tool. Each subcommand lives in its own file (commands.hpp).
// Bad input prints "error: ..." on stderr and exits with 2, having written nothing.
#include <iostream>

#include "tools/jtf/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "jtf: joint torque feedback tools (simulated joint, sensor, identification, Q design)"};
  app.require_subcommand(1);
  jtf::tools::Action action;
  jtf::tools::add_sim_commands(app, action);
  jtf::tools::add_sensor_command(app, action);
  jtf::tools::add_ident_command(app, action);
  jtf::tools::add_design_q_command(app, action);
  jtf::tools::add_autotune_command(app, action);
  jtf::tools::add_arm_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return action ? action() : 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 2;
  }
}
