// firmware/servo_commands: setpoints, modes and limits, on fake devices.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/firmware_fakes.hpp"

namespace {

using namespace jtf;
using namespace jtf::test;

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

}  // namespace
