// firmware/torque_sensor: counts -> volts -> torque (eq. 12) and the auto-zero, on fake devices.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/firmware_fakes.hpp"

namespace {

using namespace jtf;
using namespace jtf::test;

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

}  // namespace
