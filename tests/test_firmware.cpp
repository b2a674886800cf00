// The servo core on fake devices: sensor processing (eq. 12), faults, the supervisor, the PID,
// commands and configuration rejections. No simulator here.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/faults.hpp"
#include "firmware/servo.hpp"

namespace {

using namespace jtf;

struct FakeAdc final : hal::BridgeAdc {
  std::int32_t counts = 0;
  std::int32_t read_counts() override { return counts; }
};
struct FakeEncoder final : hal::Encoder {
  std::int64_t counts = 0;
  std::int64_t read_counts() override { return counts; }
};
struct FakeMotor final : hal::MotorCommand {
  float last = 12345.0f;
  int calls = 0;
  void command_torque(float tau) override {
    last = tau;
    ++calls;
  }
};

// Default config: 16-bit ADC over +/-20.48 V -> 0.625 mV per count; alpha = 1/0.03 N·m/V,
// so one count is 0.625e-3 / 0.03 = 0.0208333 N·m.
constexpr float kNmPerCount = 0.625e-3f / 0.030f;

struct Rig {
  FakeAdc adc;
  FakeEncoder encoder;
  FakeMotor motor;
  hal::ServoHal hal{adc, encoder, motor};
  Servo servo;
  explicit Rig(ServoConfig config = {}) {
    const ConfigStatus s = servo_init(servo, config);
    EXPECT_TRUE(s.ok) << s.key << ": " << s.message;
  }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) servo_tick(servo, hal);
  }
  void zero(std::int32_t offset_counts = 0) {
    adc.counts = offset_counts;
    tick(servo.config.sensor.autozero_samples);
  }
};

TEST(TorqueSensor, CountsToVoltsToTorqueByEq12) {
  ServoConfig c;
  c.sensor.autozero_samples = 0;
  c.sensor.sensor_offset_Nm = 1.5f;
  Rig rig(c);
  rig.adc.counts = 4800;  // 3.0 V -> 100 N·m at 30 mV/N·m, + beta
  rig.tick();
  EXPECT_NEAR(rig.servo.sensor.tau_sensor_V, 3.0f, 1e-6f);
  EXPECT_NEAR(rig.servo.sensor.tau_joint_Nm, 100.0f + 1.5f, 1e-3f);
}

TEST(TorqueSensor, AutoZeroAveragesTheStartUpSamplesWithTheMotorOff) {
  Rig rig;
  // Alternating 700/702 counts: mean 701 counts = 14.604 N·m of offset to remove.
  for (int i = 0; i < rig.servo.config.sensor.autozero_samples; ++i) {
    rig.adc.counts = (i % 2) ? 702 : 700;
    rig.tick();
    EXPECT_EQ(rig.motor.last, 0.0f);
  }
  ASSERT_TRUE(torque_sensor_zeroed(rig.servo.sensor));
  EXPECT_NEAR(rig.servo.sensor.sensor_offset_Nm, -701.0f * kNmPerCount, 1e-3f);
  rig.adc.counts = 701 + 480;  // +10 N·m
  rig.tick();
  EXPECT_NEAR(rig.servo.sensor.tau_joint_Nm, 480.0f * kNmPerCount, 1e-3f);
  // Modes are refused until then; accepted after.
  EXPECT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
}

TEST(TorqueSensor, ModesAreRefusedBeforeTheAutoZeroEnds) {
  Rig rig;
  rig.tick(10);
  EXPECT_EQ(servo_set_mode(rig.servo, Mode::kPosition), CommandResult::kNotReady);
  EXPECT_EQ(rig.servo.mode, Mode::kDisabled);
}

// A running joint in torque mode commanding 20 N·m, for the fault tests.
Rig& running(Rig& rig) {
  rig.zero();
  EXPECT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  EXPECT_EQ(servo_set_torque(rig.servo, 20.0f), CommandResult::kOk);
  rig.tick(200);  // slew limit 1e5 N·m/s: 20 N·m is reached in 2 ms
  EXPECT_NEAR(rig.motor.last, 20.0f, 1e-4f);
  return rig;
}

void expect_latched(Rig& rig, std::uint16_t fault) {
  EXPECT_EQ(rig.servo.faults & fault, fault);
  EXPECT_EQ(fault_code(rig.servo.faults), fault);
  EXPECT_EQ(rig.motor.last, 0.0f) << "safe reaction must act in the same tick";
  EXPECT_EQ(rig.servo.mode, Mode::kDisabled);
  EXPECT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kFaulted);
}

TEST(Supervisor, OpenBridgeAtTheUpperRailLatchesWithinOneTick) {
  Rig rig;
  running(rig);
  rig.adc.counts = 32767;
  rig.tick();
  expect_latched(rig, kFaultAdcRail);
}

TEST(Supervisor, LowerRailLatches) {
  Rig rig;
  running(rig);
  rig.adc.counts = -32768;
  rig.tick();
  expect_latched(rig, kFaultAdcRail);
}

TEST(Supervisor, OverloadAboveTwiceNominalLatches) {
  ServoConfig c;
  c.sensor.max_rate_Nm_per_s = 1e9f;  // isolate the overload check
  Rig rig(c);
  running(rig);
  rig.adc.counts = static_cast<std::int32_t>(590.0f / kNmPerCount);  // 590 N·m: healthy
  rig.tick();
  EXPECT_EQ(rig.servo.faults, 0);
  rig.adc.counts = static_cast<std::int32_t>(610.0f / kNmPerCount);  // > 600 N·m
  rig.tick();
  expect_latched(rig, kFaultOverload);
}

TEST(Supervisor, ImplausibleRateOfChangeLatches) {
  Rig rig;
  running(rig);
  // 2e5 N·m/s at 10 kHz is 20 N·m per tick: 19 N·m passes, 21 N·m does not.
  rig.adc.counts = static_cast<std::int32_t>(19.0f / kNmPerCount);
  rig.tick();
  EXPECT_EQ(rig.servo.faults, 0);
  rig.adc.counts += static_cast<std::int32_t>(21.0f / kNmPerCount);
  rig.tick();
  expect_latched(rig, kFaultTorqueRate);
}

TEST(Supervisor, FaultIsReportedUntilClearedAndRelatchesIfStillThere) {
  Rig rig;
  running(rig);
  rig.adc.counts = 32767;
  rig.tick();
  rig.adc.counts = 0;  // cause gone: still reported
  rig.tick(50);
  EXPECT_EQ(fault_code(rig.servo.faults), kFaultAdcRail);
  EXPECT_EQ(rig.motor.last, 0.0f);
  servo_clear_faults(rig.servo);
  rig.tick();
  EXPECT_EQ(rig.servo.faults, 0);
  EXPECT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  rig.adc.counts = 32767;  // cause back: latched again
  rig.tick();
  EXPECT_EQ(fault_code(rig.servo.faults), kFaultAdcRail);
}

TEST(Supervisor, ClearingFaultsOnAHealthyJointChangesNothing) {
  Rig rig;
  running(rig);
  servo_clear_faults(rig.servo);
  rig.tick();
  EXPECT_EQ(rig.servo.mode, Mode::kTorque);
  EXPECT_NEAR(rig.motor.last, 20.0f, 1e-4f);
}

TEST(Supervisor, DampedHoldOpposesTheVelocity) {
  ServoConfig c;
  c.supervisor.safe_reaction = SafeReaction::kDampedHold;
  c.supervisor.damped_hold_kd = 5.0f;
  c.encoder.velocity_filter_s = 0.0f;
  Rig rig(c);
  running(rig);
  rig.adc.counts = 32767;
  // The rotor turns at 2 rad/s: counts advance by 2 / (2 pi) * 2^20 / 10^4 per tick.
  const double per_tick = 2.0 / (2.0 * M_PI) * 1048576.0 / 1e4;
  for (int k = 1; k <= 20; ++k) {
    rig.encoder.counts = static_cast<std::int64_t>(std::llround(k * per_tick));
    rig.tick();
  }
  EXPECT_NEAR(rig.motor.last, -5.0f * 2.0f, 0.2f);  // -kd omega, quantisation of counts
}

TEST(Supervisor, WatchdogFiresWithoutSetpoints) {
  ServoConfig c;
  c.supervisor.watchdog_timeout_s = 0.01f;  // 100 ticks
  Rig rig(c);
  rig.zero();
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  servo_set_torque(rig.servo, 20.0f);
  rig.tick(100);  // 10 ms of silence: not yet
  EXPECT_EQ(rig.servo.faults, 0);
  EXPECT_NEAR(rig.motor.last, 20.0f, 1e-4f);
  rig.tick(1);
  EXPECT_EQ(fault_code(rig.servo.faults), kFaultWatchdog);
  EXPECT_EQ(rig.motor.last, 0.0f);
  servo_clear_faults(rig.servo);
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  for (int i = 0; i < 300; ++i) {  // fed every 5 ms: never fires
    if (i % 50 == 0) servo_set_torque(rig.servo, 1.0f);
    rig.tick();
  }
  EXPECT_EQ(rig.servo.faults, 0);
}

TEST(Commands, NaNAndOutOfRangeSetpointsChangeNothing) {
  Rig rig;
  rig.zero();
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kPosition), CommandResult::kOk);
  ASSERT_EQ(servo_set_position(rig.servo, {0.5f, 0.1f, 1.0f}), CommandResult::kOk);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(servo_set_position(rig.servo, {nan, 0.0f, 0.0f}), CommandResult::kNotFinite);
  EXPECT_EQ(servo_set_position(rig.servo, {0.0f, inf, 0.0f}), CommandResult::kNotFinite);
  EXPECT_EQ(servo_set_position(rig.servo, {2e4f, 0.0f, 0.0f}), CommandResult::kOutOfRange);
  EXPECT_EQ(servo_set_torque(rig.servo, nan), CommandResult::kNotFinite);
  EXPECT_EQ(servo_set_torque(rig.servo, 301.0f), CommandResult::kOutOfRange);
  EXPECT_EQ(rig.servo.position_setpoint.theta_rad, 0.5f);
  EXPECT_EQ(rig.servo.position_setpoint.omega_rad_s, 0.1f);
  EXPECT_EQ(rig.servo.position_setpoint.tau_ff_Nm, 1.0f);
  EXPECT_EQ(rig.servo.mode, Mode::kPosition);
}

TEST(Commands, TorqueModeCommandsQTauJPlusU) {
  Rig rig;
  rig.zero();
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  servo_set_torque(rig.servo, 3.0f);
  rig.adc.counts = 480;  // tau_J = 10 N·m; Q = 1 (default): tau_Md = 10 + 3 (eq. 26)
  rig.tick(100);
  EXPECT_NEAR(rig.motor.last, 480.0f * kNmPerCount + 3.0f, 1e-3f);
  servo_set_jtf(rig.servo, false);
  rig.tick(100);
  EXPECT_NEAR(rig.motor.last, 3.0f, 1e-4f);
}

TEST(Limits, TorqueAndSlewLimits) {
  ServoConfig c;
  c.limits.torque_limit_Nm = 50.0f;
  c.limits.slew_limit_Nm_per_s = 1000.0f;  // 0.1 N·m per tick
  Rig rig(c);
  rig.zero();
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  servo_set_torque(rig.servo, 40.0f);
  rig.tick();
  EXPECT_NEAR(rig.motor.last, 0.1f, 1e-5f);
  rig.tick(9);
  EXPECT_NEAR(rig.motor.last, 1.0f, 1e-4f);
  rig.adc.counts = 960;  // tau_J = 20 N·m: 20 + 40 exceeds the 50 N·m limit
  rig.tick(20000);
  EXPECT_FLOAT_EQ(rig.motor.last, 50.0f);
}

TEST(Pid, ClampingAntiWindupStopsTheIntegralAtSaturation) {
  PidConfig c;
  c.kp = 10.0f;
  c.ki = 100.0f;
  c.kd = 0.0f;
  c.output_limit_Nm = 5.0f;
  c.integrator_limit_Nm = 1000.0f;
  PidState s;
  const PidInput far{1.0f, 0.0f, 0.0f, 0.0f, 0.0f};  // kp e = 10 > 5: saturated from the start
  for (int i = 0; i < 1000; ++i) EXPECT_FLOAT_EQ(pid_step(c, 1e-3f, s, far), 5.0f);
  EXPECT_FLOAT_EQ(s.integral_Nm, 0.0f);
  // Back at the setpoint the output leaves saturation at once (no wound-up integral).
  const PidInput there{0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_FLOAT_EQ(pid_step(c, 1e-3f, s, there), 0.0f);
}

TEST(Pid, BackCalculationBleedsTheIntegralToTheSaturationBoundary) {
  PidConfig c;
  c.kp = 2.0f;
  c.ki = 10.0f;
  c.kd = 0.0f;
  c.output_limit_Nm = 5.0f;
  c.integrator_limit_Nm = 1000.0f;
  c.anti_windup = AntiWindup::kBackCalculation;
  c.back_calculation_gain_per_s = 50.0f;
  PidState s;
  const PidInput far{1.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  for (int i = 0; i < 20000; ++i) pid_step(c, 1e-3f, s, far);
  // Equilibrium of I' = ki e + kb (u - (kp e + I)) with u = 5: I = 5 - kp e + ki e / kb.
  EXPECT_NEAR(s.integral_Nm, 5.0f - 2.0f + 10.0f / 50.0f, 1e-3f);
}

TEST(Pid, DerivativeActsOnMeasurementNotOnSetpointSteps) {
  PidConfig c;
  c.kp = 0.0f;
  c.ki = 0.0f;
  c.kd = 3.0f;
  PidState s;
  // A setpoint step with no motion gives no derivative kick; measured velocity is damped.
  EXPECT_FLOAT_EQ(pid_step(c, 1e-3f, s, {1.0f, 0.0f, 0.0f, 0.0f, 0.0f}), 0.0f);
  EXPECT_FLOAT_EQ(pid_step(c, 1e-3f, s, {1.0f, 0.0f, 0.0f, 0.0f, 2.0f}), -6.0f);
  EXPECT_FLOAT_EQ(pid_step(c, 1e-3f, s, {1.0f, 2.0f, 0.5f, 0.0f, 2.0f}), 0.5f);
}

TEST(Pid, ModeChangeIsBumpless) {
  Rig rig;
  rig.zero();
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  servo_set_torque(rig.servo, 15.0f);
  rig.adc.counts = 240;  // tau_J = 5 N·m, Q = 1: tau_Md = 20 N·m
  rig.tick(300);
  const float before = rig.motor.last;
  ASSERT_NEAR(before, 20.0f, 1e-3f);
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kPosition), CommandResult::kOk);
  rig.tick();
  EXPECT_NEAR(rig.motor.last, before, 1e-3f);
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  rig.tick();
  EXPECT_NEAR(rig.motor.last, before, 1e-2f);
}

// Configuration rejections: the key is named and the previous configuration stays in force.
void expect_rejected(ServoConfig bad, const char* key) {
  Rig rig;
  const ServoConfig before = rig.servo.config;
  const ConfigStatus s = servo_configure(rig.servo, bad);
  EXPECT_FALSE(s.ok) << key;
  EXPECT_STREQ(s.key, key);
  EXPECT_GT(std::string(s.message).size(), 5u);
  EXPECT_EQ(rig.servo.config.pid.kp, before.pid.kp);
  EXPECT_EQ(rig.servo.config.rate_Hz, before.rate_Hz);
  EXPECT_EQ(rig.servo.q_filter.gain, 1.0f);
}

TEST(Config, RejectsNaNGain) {
  ServoConfig c;
  c.pid.kp = std::numeric_limits<float>::quiet_NaN();
  expect_rejected(c, "pid.kp");
}

TEST(Config, RejectsNegativeGain) {
  ServoConfig c;
  c.pid.kd = -1.0f;
  expect_rejected(c, "pid.kd");
}

TEST(Config, RejectsRateOutOfRange) {
  ServoConfig c;
  c.rate_Hz = 60000.0f;
  expect_rejected(c, "servo.rate_Hz");
  c.rate_Hz = 50.0f;
  expect_rejected(c, "servo.rate_Hz");
}

TEST(Config, RejectsUnstableQ) {
  ServoConfig c;
  const double num[] = {1.0}, den[] = {1.0, -2.0};  // 1/(s - 2)
  ASSERT_TRUE(make_continuous_tf(num, 1, den, 2, c.q_filter));
  expect_rejected(c, "q_filter");
}

TEST(Config, RejectsImproperQ) {
  ServoConfig c;
  const double num[] = {1.0, 0.0, 1.0}, den[] = {1.0, 10.0};  // (s^2 + 1)/(s + 10)
  ASSERT_TRUE(make_continuous_tf(num, 3, den, 2, c.q_filter));
  expect_rejected(c, "q_filter");
}

TEST(Config, RejectsZeroSensorGain) {
  ServoConfig c;
  c.sensor.sensor_gain_Nm_per_V = 0.0f;
  expect_rejected(c, "sensor.sensor_gain_Nm_per_V");
}

TEST(Config, AcceptsADesignedQAndUsesIt) {
  Rig rig;
  ServoConfig c = rig.servo.config;
  const double num[] = {100.0}, den[] = {1.0, 100.0};  // first-order low-pass, DC gain 1
  ASSERT_TRUE(make_continuous_tf(num, 1, den, 2, c.q_filter));
  const ConfigStatus s = servo_configure(rig.servo, c);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_EQ(rig.servo.q_filter.count, 1);
  rig.zero();
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  servo_set_torque(rig.servo, 0.0f);
  rig.adc.counts = 480;
  rig.tick(1);
  // One tick of a 100 rad/s low-pass at 10 kHz (Tustin): y1 = b0 x = x (wT/2)/(1 + wT/2).
  const float x = 480.0f * kNmPerCount;
  EXPECT_NEAR(rig.motor.last, x * 0.005f / 1.005f, 1e-4f);
  rig.tick(2000);  // 20 time constants: at the DC gain
  EXPECT_NEAR(rig.motor.last, x, 1e-3f);
}

TEST(Config, RateChangeWhileRunningIsRefused) {
  Rig rig;
  rig.zero();
  ASSERT_EQ(servo_set_mode(rig.servo, Mode::kTorque), CommandResult::kOk);
  ServoConfig c = rig.servo.config;
  c.rate_Hz = 1000.0f;
  EXPECT_FALSE(servo_configure(rig.servo, c).ok);
  EXPECT_EQ(rig.servo.config.rate_Hz, 10000.0f);
}

}  // namespace
