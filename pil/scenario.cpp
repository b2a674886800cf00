#include "pil/scenario.hpp"

#include <cmath>
#include <cstring>

#include "common/constants.hpp"
#include "firmware/can/protocol.hpp"
#include "firmware/supervisor.hpp"

namespace jtf::pil {
namespace {

constexpr std::uint8_t kNode = 1;
constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull, kFnvPrime = 0x100000001b3ull;

// The servo core's defaults (the chapter's gains) with an order-4 Q(s): a Butterworth low-pass
// at 100 Hz, Q = wc^4 / (s^4 + 2.6131 wc s^3 + 3.4142 wc^2 s^2 + 2.6131 wc^3 s + wc^4), plain
// Tustin (no pre-warp: tan would differ between the C libraries), and the setpoint watchdog.
ServoConfig servo_config() {
  ServoConfig c;
  c.rate_Hz = kRateHz;
  const double wc = 2.0 * kPi * 100.0;
  const double a = 2.613125929752753,
               b = 3.414213562373095;  // 2 (cos pi/8 + cos 3pi/8), 2 + sqrt 2
  c.q_filter = {
      {wc * wc * wc * wc}, 1, {1.0, a * wc, b * wc * wc, a * wc * wc * wc, wc * wc * wc * wc}, 5};
  c.supervisor.watchdog_timeout_s = kWatchdogS;
  return c;
}

hal::CanFrame frame(can::Function function, std::initializer_list<std::uint8_t> data) {
  hal::CanFrame f;
  f.id = can::can_id(function, kNode);
  f.dlc = static_cast<std::uint8_t>(data.size());
  std::size_t i = 0;
  for (std::uint8_t byte : data) f.data[i++] = byte;
  return f;
}

char* append(char* at, const char* end, const char* text) {
  while (*text != '\0' && at < end - 1) *at++ = *text++;
  *at = '\0';
  return at;
}

char* append_unsigned(char* at, const char* end, std::uint64_t value) {
  char digits[24];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0 && n < 20);
  while (n > 0 && at < end - 1) *at++ = digits[--n];
  *at = '\0';
  return at;
}

char* append_hex64(char* at, const char* end, std::uint64_t value) {
  at = append(at, end, "0x");
  for (int shift = 60; shift >= 0 && at < end - 1; shift -= 4)
    *at++ = "0123456789abcdef"[(value >> shift) & 0xF];
  *at = '\0';
  return at;
}

}  // namespace

const char* to_string(InjectedFault fault) {
  switch (fault) {
    case InjectedFault::kNone: return "none";
    case InjectedFault::kBridgeOpen: return "bridge_open";
    case InjectedFault::kSetpointWatchdog: return "setpoint_watchdog";
    case InjectedFault::kEncoderError: return "encoder_error";
    case InjectedFault::kAdcDataReady: return "adc_data_ready";
    case InjectedFault::kOverrun: return "overrun";
  }
  return "unknown";
}

bool parse_fault(const char* name, InjectedFault& fault) {
  for (InjectedFault f : kInjectedFaults) {
    if (std::strcmp(name, to_string(f)) == 0) {
      fault = f;
      return true;
    }
  }
  return false;
}

bool parse_fault_tick(const char* text, std::uint32_t& tick) {
  if (text == nullptr || *text == '\0') return false;
  std::uint64_t value = 0;
  for (const char* c = text; *c != '\0'; ++c) {
    if (*c < '0' || *c > '9') return false;
    value = 10u * value + static_cast<std::uint64_t>(*c - '0');
    if (value > kLastFaultTick) return false;  // also stops any overflow
  }
  if (value < kFirstFaultTick) return false;
  tick = static_cast<std::uint32_t>(value);
  return true;
}

Scenario::Scenario(const ScenarioConfig& config, Counter counter, std::uint32_t counter_period)
    : config_(config),
      counter_(counter),
      counter_period_(counter_period),
      plant_(PlantConfig{}, 1.0 / static_cast<double>(kRateHz)) {}

bool Scenario::init() {
  if (!servo_init(servo_, servo_config()).ok) return false;
  return can::joint_node_init(node_, kNode, servo_);
}

void Scenario::host_frames(std::uint32_t tick) {
  using can::Function;
  if (tick == kEnableTick) bus_.host_send(frame(Function::kSetMode, {0x01}));
  const bool silent =
      config_.fault == InjectedFault::kSetpointWatchdog && tick >= config_.fault_tick;
  if (tick >= kEnableTick && tick < kDisableTick && (tick - kEnableTick) % kSetpointPeriod == 0 &&
      !silent)
    bus_.host_send(frame(Function::kPositionSetpoint, {0x00, 0x00, 0x00, 0x3F, 0, 0, 0, 0}));
  if (tick == kDisableTick) bus_.host_send(frame(Function::kSetMode, {0x00}));
}

void Scenario::fold(const void* bytes, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(bytes);
  for (std::size_t i = 0; i < size; ++i) result_.hash = (result_.hash ^ p[i]) * kFnvPrime;
}

void Scenario::tick() {
  if (result_.ticks == 0) result_.hash = kFnvOffset;
  const std::uint32_t t = result_.ticks;
  host_frames(t);

  // The devices, as the board's drivers serve them (hal/stm32f405: ads131m02, as5047p).
  const bool injected = t >= config_.fault_tick;
  const std::int32_t conversion = plant_.sample_adc();
  if (!(injected && config_.fault == InjectedFault::kAdcDataReady)) {  // else: no data-ready,
    adc_.counts = conversion;                                          // the last one stays
    if (++adc_.sequence == 0) adc_.sequence = 1;
  }
  if (injected && config_.fault == InjectedFault::kBridgeOpen)
    adc_.counts = (std::int32_t{1} << (servo_.config.sensor.adc_bits - 1)) - 1;  // the rail
  encoder_.last_read_bad = injected && config_.fault == InjectedFault::kEncoderError;
  if (!encoder_.last_read_bad) encoder_.counts = plant_.encoder_counts();  // else: kept

  // An overrun the runner saw, reported before the tick (board/main.cpp does the same).
  if (overrun_) servo_report_faults(servo_, bit(Fault::kOverrun));
  overrun_ = false;

  const std::uint32_t c0 = counter_ != nullptr ? counter_() : 0;
  servo_tick(servo_, adc_, encoder_, motor_);  // the final device classes, as on the board
  const std::uint32_t c1 = counter_ != nullptr ? counter_() : 0;
  can::joint_node_tick(node_, servo_, bus_);
  const std::uint32_t c2 = counter_ != nullptr ? counter_() : 0;
  const auto between = [this](std::uint32_t from, std::uint32_t to) {
    return counter_period_ == 0 ? to - from : (to + counter_period_ - from) % counter_period_;
  };
  servo_counts_ += between(c0, c1);
  const std::uint32_t full = between(c0, c2);
  full_counts_ += full;
  if (full > max_full_counts_) max_full_counts_ = full;

  hal::CanFrame sent;
  while (bus_.host_receive(sent)) {  // bounded: the wire holds at most kDepth frames
    fold(&sent.id, sizeof sent.id);
    fold(&sent.dlc, 1);
    fold(sent.data, sent.dlc);
    ++result_.frames_sent;
  }
  fold(&motor_.command_Nm, sizeof motor_.command_Nm);

  if (servo_.faults != 0 && result_.fault_detected_tick == 0) result_.fault_detected_tick = t + 1;
  if (result_.fault_detected_tick != 0 && result_.torque_off_tick == 0 && motor_.command_Nm == 0.0f)
    result_.torque_off_tick = t + 1;
  if (t >= kEnableTick + kSettleTicks && t < kDisableTick) {
    const double error = static_cast<double>(kSetpointRad) - plant_.theta_rotor_rad();
    error_sum_ += error * error;
    ++error_count_;
  }

  plant_.set_motor_command(static_cast<double>(motor_.command_Nm));
  plant_.step();
  if (config_.fault == InjectedFault::kOverrun && t == config_.fault_tick) {
    for (std::uint32_t i = 0; i < kOverrunLoop; ++i) asm volatile("" ::: "memory");  // stalled
  }
  ++result_.ticks;
  result_.faults = servo_.faults;
  result_.frames_rejected = node_.frames_rejected;
  if (done() && error_count_ > 0)  // sqrt: correctly rounded in both C libraries
    result_.rms_error_rad = std::sqrt(error_sum_ / error_count_);
}

int Scenario::exit_code() const {
  const ScenarioResult& r = result_;
  if (config_.fault == InjectedFault::kNone)
    return r.faults == 0 && r.frames_rejected == 0 && r.ticks == config_.ticks ? 0 : 1;
  // When the fault becomes detectable: in the fault tick for the rail and the encoder's flag;
  // for the watchdog, once the silence since the last setpoint exceeds the timeout; for the ADC,
  // once max_stale_ticks ticks went without a conversion; for an overrun, after the tick.
  std::uint32_t detectable = config_.fault_tick;
  if (config_.fault == InjectedFault::kSetpointWatchdog) {
    const std::uint32_t last =
        config_.fault_tick - 1 - (config_.fault_tick - 1 - kEnableTick) % kSetpointPeriod;
    detectable = last + static_cast<std::uint32_t>(kWatchdogS * kRateHz);
  }
  if (config_.fault == InjectedFault::kAdcDataReady)
    detectable += static_cast<std::uint32_t>(servo_.config.sensor.max_stale_ticks) - 1;
  if (config_.fault == InjectedFault::kOverrun) detectable += 1;
  if (r.fault_detected_tick == 0 || r.torque_off_tick == 0) return 1;
  return r.torque_off_tick <= detectable + 2 ? 0 : 1;
}

char* format_fixed9(double x, char* out) {
  const std::uint64_t scaled = static_cast<std::uint64_t>(x * 1e9 + 0.5);
  char* end = out + 24;
  char* at = append_unsigned(out, end, scaled / 1000000000u);
  at = append(at, end, ".");
  const std::uint64_t frac = scaled % 1000000000u;
  for (std::uint64_t div = 100000000u; div > 0 && at < end - 1; div /= 10)
    *at++ = static_cast<char>('0' + (frac / div) % 10);
  *at = '\0';
  return out;
}

void format_result_line(const ScenarioResult& r, char* out, std::size_t size) {
  const char* end = out + size;
  char number[24];
  char* at = append(out, end, "pil: ticks=");
  at = append_unsigned(at, end, r.ticks);
  at = append(at, end, " rms_error_rad=");
  at = append(at, end, format_fixed9(r.rms_error_rad, number));
  at = append(at, end, " hash=");
  append_hex64(at, end, r.hash);
}

}  // namespace jtf::pil
