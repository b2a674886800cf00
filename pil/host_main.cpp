// jtf-pil-host: the processor-in-the-loop scenario (scenario.hpp) run on the host, from the same
// sources as the board image. Prints the result line the target prints (without
// instructions_per_tick) and exits with the scenario's status.
//   jtf-pil-host [--fault none|bridge_open|setpoint_watchdog|encoder_error|adc_data_ready|overrun]
//                [--fault-tick N]   (N in [kFirstFaultTick, kLastFaultTick], scenario.hpp)
#include <cstdio>
#include <cstring>

#include "pil/scenario.hpp"

int main(int argc, char** argv) {
  jtf::pil::ScenarioConfig config;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--fault") == 0 && i + 1 < argc) {
      if (!jtf::pil::parse_fault(argv[++i], config.fault)) {
        std::fprintf(stderr, "jtf-pil-host: unknown fault '%s'\n", argv[i]);
        return 2;
      }
    } else if (std::strcmp(argv[i], "--fault-tick") == 0 && i + 1 < argc) {
      if (!jtf::pil::parse_fault_tick(argv[++i], config.fault_tick)) {
        std::fprintf(stderr,
                     "jtf-pil-host: --fault-tick: must be a whole number in [%u, %u] (after the "
                     "enable at tick %u, and detected with the torque off before the disable at "
                     "tick %u), got '%s'\n",
                     jtf::pil::kFirstFaultTick, jtf::pil::kLastFaultTick, jtf::pil::kEnableTick,
                     jtf::pil::kDisableTick, argv[i]);
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: jtf-pil-host [--fault NAME] [--fault-tick N]\n");
      return 2;
    }
  }
  static jtf::pil::Scenario scenario(config);
  if (!scenario.init()) {
    std::fprintf(stderr, "jtf-pil-host: the servo refused the scenario's configuration\n");
    return 2;
  }
  while (!scenario.done()) {
    const bool stalled = config.fault == jtf::pil::InjectedFault::kOverrun &&
                         scenario.result().ticks == config.fault_tick;
    scenario.tick();
    if (stalled) scenario.report_overrun();  // the target's SysTick sees the stall itself
  }
  char line[160];
  jtf::pil::format_result_line(scenario.result(), line, sizeof line);
  const jtf::pil::ScenarioResult& r = scenario.result();
  std::printf("%s\n", line);
  std::printf("pil: fault=%s detected_tick=%u torque_off_tick=%u faults=0x%x frames_sent=%u\n",
              jtf::pil::to_string(config.fault), r.fault_detected_tick, r.torque_off_tick,
              static_cast<unsigned>(r.faults), r.frames_sent);
  return scenario.exit_code();
}
