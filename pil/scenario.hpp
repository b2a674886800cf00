// The processor-in-the-loop scenario, one source for the board image run in QEMU
// (target_main.cpp) and its host twin (host_main.cpp): the servo core with an order-4 Q(s)
// against the fixed-size plant (plant.hpp), the robot-bus node fed the README's cansend frames
// at fixed ticks, every tick's motor command and every frame the node sent folded into a
// 64-bit FNV-1a hash. Host and target compute the same bits, so they print the same line.
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/can/joint_node.hpp"
#include "firmware/servo.hpp"
#include "hal/bridge_adc.hpp"
#include "hal/encoder.hpp"
#include "hal/motor.hpp"
#include "pil/plant.hpp"
#include "pil/wire_bus.hpp"

namespace jtf::pil {

// A fault the run injects at ScenarioConfig::fault_tick: each one the board can detect.
enum class InjectedFault : std::uint8_t {
  kNone,
  kBridgeOpen,        // the bridge ADC reads its positive rail (an open bridge)
  kSetpointWatchdog,  // the host stops sending setpoints
  kEncoderError,      // the encoder's readings carry its error flag (position kept)
  kAdcDataReady,      // the bridge ADC's data-ready stops: no new conversion
  kOverrun,           // one tick takes longer than the tick period
};
inline constexpr InjectedFault kInjectedFaults[] = {
    InjectedFault::kNone,         InjectedFault::kBridgeOpen,   InjectedFault::kSetpointWatchdog,
    InjectedFault::kEncoderError, InjectedFault::kAdcDataReady, InjectedFault::kOverrun};
const char* to_string(InjectedFault fault);
bool parse_fault(const char* name, InjectedFault& fault);  // "none", "bridge_open", ...

struct ScenarioConfig {
  std::uint32_t ticks = 20000;  // 2 s at 10 kHz
  InjectedFault fault = InjectedFault::kNone;
  std::uint32_t fault_tick = 10000;
};

// The schedule of the README's frames for node 1 (README "Commanding a joint over CAN").
inline constexpr std::uint32_t kEnableTick = 1500;     // 041#01 (after the 1000-sample auto-zero)
inline constexpr std::uint32_t kSetpointPeriod = 100;  // 081#0000003F00000000 every 10 ms
inline constexpr std::uint32_t kDisableTick = 19000;   // 041#00
inline constexpr float kSetpointRad = 0.5f;
inline constexpr std::uint32_t kSettleTicks = 5000;  // rms error from enable + 0.5 s to disable
// The injected overrun: a busy loop of this many iterations inside the fault tick (on the
// emulated Cortex-M4 two instructions each: four times the 100,000-instruction tick period).
inline constexpr std::uint32_t kOverrunLoop = 200000;

// The scenario's servo rate and setpoint watchdog timeout.
inline constexpr float kRateHz = 10000.0f;
inline constexpr float kWatchdogS = 0.05f;
// The fault ticks whose verdict (the torque off within 2 ticks of the fault becoming detectable)
// the run checks on an enabled joint: after the enable, and early enough that the latest
// detection, the watchdog's (its timeout after the last setpoint before the fault), and the
// 2 ticks fall before the disable (which turns the torque off anyway). Tick 0 faulted the
// auto-zero, so the joint was never enabled; a tick past the run injected nothing.
inline constexpr std::uint32_t kFirstFaultTick = kEnableTick + 1;
inline constexpr std::uint32_t kLastFaultTick =
    kDisableTick - static_cast<std::uint32_t>(kWatchdogS * kRateHz) - 3;
// A decimal whole number in [kFirstFaultTick, kLastFaultTick], all of `text` (no sign, no
// spaces, no trailing characters); false otherwise.
bool parse_fault_tick(const char* text, std::uint32_t& tick);

struct ScenarioResult {
  std::uint32_t ticks = 0;
  double rms_error_rad = 0.0;
  std::uint64_t hash = 0;
  FaultBits faults = 0;
  std::uint32_t frames_rejected = 0, frames_sent = 0;
  std::uint32_t fault_detected_tick = 0;  // first tick with a latched fault (0: none)
  std::uint32_t torque_off_tick = 0;      // first tick at or after it commanding 0 N·m
};

class Scenario {
 public:
  // A counter the target reads around the tick (instructions, by way of SysTick under QEMU's
  // -icount), counting up modulo counter_period; nullptr on the host.
  using Counter = std::uint32_t (*)();

  explicit Scenario(const ScenarioConfig& config, Counter counter = nullptr,
                    std::uint32_t counter_period = 0);
  bool init();  // false: the servo or node refused the configuration
  void tick();  // frames in, the servo tick, the node, frames out, the plant step
  // What runs the tick found it overran (the target: SysTick wrapped during the tick; the host
  // twin: after the tick that injected one): reported to the supervisor before the next tick.
  void report_overrun() { overrun_ = true; }
  bool done() const { return result_.ticks >= config_.ticks; }
  const ScenarioResult& result() const { return result_; }
  // 0 when the run is what it should be: no fault unless one was injected; an injected fault
  // detected and the torque off within 2 ticks of it.
  int exit_code() const;
  // Counter ticks spent in servo_tick, and in servo_tick + joint_node_tick, summed.
  std::uint64_t servo_counts() const { return servo_counts_; }
  std::uint64_t full_counts() const { return full_counts_; }
  std::uint32_t max_full_counts() const { return max_full_counts_; }  // the slowest tick
  const Servo& servo() const { return servo_; }

 private:
  struct Adc final : hal::BridgeAdc {  // the latest conversion, as the board's driver serves it
    std::int32_t counts = 0;
    std::uint32_t sequence = 0;
    std::int32_t read_counts() override { return counts; }
    std::uint32_t conversion_sequence() override { return sequence; }
  };
  struct Encoder final : hal::Encoder {  // the latest good position, and the last read's check
    std::int64_t counts = 0;
    bool last_read_bad = false;
    std::int64_t read_counts() override { return counts; }
    bool reading_failed() override { return last_read_bad; }
  };
  struct Motor final : hal::MotorCommand {
    float command_Nm = 0.0f;
    void command_torque(float tau_motor_cmd_Nm) override { command_Nm = tau_motor_cmd_Nm; }
  };
  void host_frames(std::uint32_t tick);
  void fold(const void* bytes, std::size_t size);

  ScenarioConfig config_;
  Counter counter_;
  std::uint32_t counter_period_;
  Plant plant_;
  Adc adc_;
  Encoder encoder_;
  Motor motor_;
  Servo servo_;
  can::JointNode node_;
  WireBus bus_;
  ScenarioResult result_;
  bool overrun_ = false;
  double error_sum_ = 0.0;
  std::uint32_t error_count_ = 0;
  std::uint64_t servo_counts_ = 0, full_counts_ = 0;
  std::uint32_t max_full_counts_ = 0;
};

// "0.123456789": x >= 0 with nine decimals, by integer arithmetic (the board has no printf of
// floating point), into out (at least 24 bytes). Returns out.
char* format_fixed9(double x, char* out);
// The result line both sides print (without instructions_per_tick on the host).
void format_result_line(const ScenarioResult& r, char* out, std::size_t size);

}  // namespace jtf::pil
