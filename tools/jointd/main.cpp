// jointd: the joint firmware running on Linux. The servo core and the robot-bus node run at the
// servo rate on a fixed-rate loop; the plant is the simulated joint (--drive sim, default) or a
// CiA 402 drive on a second bus (--drive canopen:IFACE).
//   jointd --can vcan0|none --node 1 [--drive sim|canopen:vcan1] [--config FILE] [--seconds T]
//          [--realtime] [--lock-memory] [--overrun-fault] [--measure-jitter SECONDS]
//          [--save-path FILE]
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <memory>
#include <utility>

#include "closed_loop/linux/drive.hpp"
#include "closed_loop/rig_config.hpp"
#include "closed_loop/saved_config.hpp"
#include "closed_loop/sim_joint.hpp"
#include "firmware/can/joint_node.hpp"
#include "firmware/supervisor.hpp"
#include "hal/linux/loop_runner.hpp"
#include "hal/linux/socketcan.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "tools/lib/atomic_file.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct SaveTarget {
  std::string path;
};

// SAVE_CONFIG: closed_loop/saved_config (every parameter, the rates, the Q in force) written
// atomically (a kill or a power cut during the save leaves the old file or the new one).
jtf::can::SaveOutcome save_config(void* context, const jtf::Servo& servo,
                                  const jtf::can::JointNode& node) {
  const auto* target = static_cast<const SaveTarget*>(context);
  const std::string error = jtf::tools::write_file_atomically(
      target->path, jtf::closed_loop::saved_config_yaml(servo, node));
  if (!error.empty()) std::cerr << "jointd: SAVE_CONFIG: " << error << "\n";
  return error.empty() ? jtf::can::SaveOutcome::kSaved : jtf::can::SaveOutcome::kFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointd: the JTF joint firmware on Linux (SocketCAN)"};
  std::string interface = "vcan0", drive_spec = "sim", config_path, save_path;
  int node_id = 1;
  double seconds = 0.0, jitter_seconds = 0.0;
  bool realtime = false, lock_memory = false, overrun_fault = false;
  app.add_option("--can", interface,
                 "robot bus interface; none: no bus (the node's frames go nowhere, e.g. to "
                 "measure the loop alone)");
  app.add_option("--node", node_id, "node id 1..63")->check(CLI::Range(1, 63));
  app.add_option("--drive", drive_spec, "sim | canopen:IFACE");
  app.add_option("--config", config_path, "YAML rig configuration");
  app.add_option("--seconds", seconds, "stop after this long (0: until SIGINT/SIGTERM)");
  app.add_flag("--realtime", realtime, "SCHED_FIFO priority 80");
  app.add_flag("--lock-memory", lock_memory, "mlockall");
  app.add_flag("--overrun-fault", overrun_fault,
               "a missed servo period latches the overrun fault (for a real-time kernel; a plain "
               "one misses periods now and then)");
  app.add_option("--measure-jitter", jitter_seconds,
                 "run this long, then print wake-up latency percentiles (cf. cyclictest)");
  app.add_option("--save-path", save_path, "where SAVE_CONFIG writes (default jointd-NODE.yaml)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  // A run of at most kMaxSeconds (0: until SIGINT/SIGTERM): -1, NaN or 1e9 ran forever.
  constexpr double kMaxSeconds = 1.0e6;
  for (const auto& [option, value] :
       {std::pair{"--seconds", seconds}, std::pair{"--measure-jitter", jitter_seconds}}) {
    if (!(value >= 0.0 && value <= kMaxSeconds)) {
      std::cerr << "error: " << option << ": must be in [0, 1e6] s (0: until stopped)\n";
      return 2;
    }
  }
  if (jitter_seconds > 0.0) seconds = jitter_seconds;

  jtf::closed_loop::RigConfig rig = jtf::closed_loop::default_rig_config();
  std::unique_ptr<jtf::closed_loop::SimJoint> joint;
  std::unique_ptr<jtf::closed_loop::Drive> drive;
  std::string error;
  try {
    if (!config_path.empty()) rig = jtf::closed_loop::load_rig_config(config_path, rig);
    joint = std::make_unique<jtf::closed_loop::SimJoint>(rig.plant, rig.servo);
    drive = jtf::closed_loop::make_drive(drive_spec, *joint,
                                         jtf::closed_loop::drive_cycle_ticks(rig), error);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  if (!drive) {
    std::cerr << "error: --drive: " << error << "\n";
    return 2;
  }

  jtf::hal::linux_can::SocketCan bus;
  // --can none: an in-process bus with no other endpoint, so every frame the node sends goes
  // nowhere and none arrives (the loop and the node do all their work but the socket calls).
  jtf::hal::loopback::LoopbackBus no_bus;
  jtf::hal::CanBus* robot_bus = &bus;
  const bool has_bus = interface != "none";
  // Kernel filters: standard data frames for this node and for the broadcast node 0.
  const std::uint32_t mask = 0x3Fu | 0x80000000u | 0x40000000u;
  const jtf::hal::linux_can::CanFilter filters[2] = {{static_cast<std::uint32_t>(node_id), mask},
                                                     {0u, mask}};
  if (!has_bus) {
    robot_bus = no_bus.attach();
  } else if (!bus.open(interface, filters, 2, error)) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  jtf::can::JointNode node;
  jtf::can::joint_node_init(node, static_cast<std::uint8_t>(node_id), joint->servo);
  jtf::closed_loop::apply_node_settings(rig, joint->servo, node);
  SaveTarget save_target{save_path.empty() ? "jointd-" + std::to_string(node_id) + ".yaml"
                                           : save_path};
  node.save_config = save_config;
  node.save_context = &save_target;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  jtf::hal::linux_loop::LoopRunner loop;
  jtf::hal::linux_loop::LoopOptions options;
  options.rate_Hz = static_cast<double>(rig.servo.rate_Hz);
  options.realtime = realtime;
  options.lock_memory = lock_memory;
  std::string loop_warning;
  if (!loop.start(options, loop_warning)) std::cerr << "warning: " << loop_warning << "\n";
  std::cerr << "jointd: node " << node_id << " on " << interface << ", " << options.rate_Hz
            << " Hz, drive " << drive_spec << std::endl;

  const auto ticks_limit = static_cast<std::uint64_t>(seconds * options.rate_Hz);
  std::uint64_t bus_off_wait = 0;
  while (!g_stop && (ticks_limit == 0 || loop.ticks() < ticks_limit)) {
    const std::uint64_t missed = loop.wait_next();
    if (overrun_fault && missed != 0)
      jtf::servo_report_faults(joint->servo, jtf::bit(jtf::Fault::kOverrun));
    if (has_bus && bus.bus_off() && ++bus_off_wait % 1000 == 0) bus.restart();  // ~ once a second
    jtf::can::joint_node_tick(node, joint->servo, *robot_bus);
    drive->tick();  // the servo tick with the drive's motor/encoder, then the plant
  }
  if (!drive->stop(error)) std::cerr << "warning: --drive " << drive_spec << ": " << error << "\n";
  const auto& s = bus.stats();
  std::cerr << "jointd: stopped after " << loop.ticks() << " ticks; frames accepted "
            << node.frames_accepted << ", rejected " << node.frames_rejected << ", other nodes "
            << node.frames_other_nodes << ", bus errors " << s.error_frames << ", bus-off "
            << s.bus_off_events << std::endl;
  if (jitter_seconds > 0.0)
    std::cout << jtf::hal::linux_loop::format_latency(loop.stats()) << std::endl;
  return 0;
}
