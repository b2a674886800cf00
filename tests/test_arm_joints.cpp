// jointd --arm's core (closed_loop/arm_joints: n joint firmwares on one simulated arm) and the
// host's arm controller over the robot bus (tools/arm/arm_bus), on the in-process bus: the
// client's idle wait ticks the arm, so the run is the SocketCAN one without the sockets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "closed_loop/arm_joints.hpp"
#include "closed_loop/arm_loop.hpp"
#include "closed_loop/arm_run.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "tools/arm/arm_bus.hpp"
#include "tools/can/bus_client.hpp"

namespace {

using namespace jtf;

ServoConfig servo_1kHz() {
  ServoConfig c;
  c.rate_Hz = 1000.0f;
  return c;
}

// The arm's nodes and the host's client on one in-process bus.
struct ArmOnBus {
  closed_loop::ArmJoints arm;
  hal::loopback::LoopbackBus bus;
  std::vector<hal::CanBus*> node_ports;
  hal::loopback::Endpoint* host_port;
  std::unique_ptr<can::BusClient> client;

  explicit ArmOnBus(const sim::ArmConfig& config, const ServoConfig& servo = servo_1kHz())
      : arm(config, servo) {
    for (int i = 0; i < arm.joints(); ++i) node_ports.push_back(bus.attach());
    host_port = bus.attach();
    client = std::make_unique<can::BusClient>(*host_port, [this] { arm.tick(node_ports.data()); });
  }
};

TEST(ArmJoints, BrakesHoldTheArmUntilAJointIsEnabledAndAgainWhenAllAreDisabled) {
  ArmOnBus a{sim::ArmConfig{}};
  const Eigen::VectorXd theta0 = a.arm.arm.theta_rad();
  // At rest on the trajectory's start, every sensor holding its link's weight.
  const Eigen::VectorXd start = closed_loop::arm_reference(0.0, 3, 0.5).theta_rad;
  EXPECT_LT((theta0 - start).cwiseAbs().maxCoeff(), 1e-12);
  for (int k = 0; k < 200; ++k) a.arm.tick(a.node_ports.data());
  EXPECT_TRUE(a.arm.brakes_on());
  EXPECT_EQ(a.arm.arm.theta_rad(), theta0);  // exactly: the arm is not integrated
  EXPECT_NEAR(a.arm.time_s(), 0.2, 1e-12);
  // Node 2 enabled in torque mode, zero torque, JTF off: the brakes release and the arm falls
  // (g(q) has no motor torque against it).
  a.client->jtf(2, false);
  a.client->set_mode(2, can::ModeCommand::kSelectTorque);
  a.client->set_mode(2, can::ModeCommand::kEnable);
  a.client->torque(2, 0.0f);
  for (int k = 0; k < 50; ++k) a.arm.tick(a.node_ports.data());
  EXPECT_FALSE(a.arm.brakes_on());
  EXPECT_GT((a.arm.arm.theta_rad() - theta0).cwiseAbs().maxCoeff(), 1e-3);
  a.client->disable_all();
  for (int k = 0; k < 2; ++k) a.arm.tick(a.node_ports.data());
  EXPECT_TRUE(a.arm.brakes_on());
  const Eigen::VectorXd held = a.arm.arm.theta_rad();
  for (int k = 0; k < 100; ++k) a.arm.tick(a.node_ports.data());
  EXPECT_EQ(a.arm.arm.theta_rad(), held);
  EXPECT_LT(a.arm.arm.theta_dot_rad_s().norm(), 1e-12);
}

TEST(ArmJoints, EachNodeAnswersForItsOwnJoint) {
  ArmOnBus a{sim::ArmConfig{}};
  for (std::uint8_t node = 1; node <= 3; ++node) {
    const can::ParamReply r = a.client->read_param(node, can::Param::kNodeId, can::Seconds{1.0});
    ASSERT_TRUE(r.ok()) << can::describe(r);
    EXPECT_EQ(r.value, static_cast<float>(node));
  }
  // Each node's TELEMETRY_STATE carries its own sensor: tau_S = 0.030 V/(N·m) tau_J.
  const Eigen::VectorXd tau_J = a.arm.arm.tau_joint_Nm();
  for (std::uint8_t node = 1; node <= 3; ++node) {
    const auto records = a.client->collect_telemetry(node, 2, can::Seconds{1.0});
    ASSERT_EQ(records.size(), 2u);
    // The ADC's step: 2 x 20.48 V / 2^16.
    EXPECT_NEAR(records.back().state.tau_sensor_V, 0.030 * tau_J(node - 1), 0.5 * 6.25e-4);
  }
}

void print(const char* what, const tools::ArmBusResult& r) {
  std::printf("%-28s final", what);
  for (double e : r.run.final_error_rad) std::printf(" %.3e", e);
  std::printf("  rms");
  for (double e : r.run.rms_error_rad) std::printf(" %.3e", e);
  std::printf("  ticks %lld skipped %lld\n", static_cast<long long>(r.run.ticks),
              static_cast<long long>(r.skipped_periods));
}

tools::ArmBusOptions bus_options(closed_loop::ArmControllerKind kind, double seconds) {
  tools::ArmBusOptions o;
  o.run.controller = kind;
  o.run.seconds = seconds;
  o.run.trace_every = 0;
  o.watchdog_timeout_s = 1.0;  // the in-process run is paced by the host alone
  return o;
}

// With exact sensors eq. 10 leaves only the delays' error. The host's u (eq. 10 without tau_J,
// which the firmware feeds back itself every servo tick) is computed from a measurement up to
// two control periods old (telemetry sent, the setpoint applied from the next tick), and the
// friction term b_v theta' from the firmware's velocity estimate, which lags 1.5 ms more (the
// 1 ms velocity filter and half a tick of differencing). On the fastest joint (joint 3:
// |d3 theta_d/dt3| < 20 rad/s^3, |theta_d''| < 5.2 rad/s^2, J = 1 kg m^2, |T| < 1.2, b_v = 8
// N·m·s/rad) that is |du| < 1.2 * 20 * 2e-3 + 8 * 5.2 * 3.5e-3 = 0.19 N·m, so
// |e| < 0.19 / (J G_P) = 4.9e-4 rad.
constexpr double kBusDelayErrorBound_rad = 4.9e-4;

TEST(ArmOverBus, JtfTracksWithExactSensors) {
  ArmOnBus a{sim::ArmConfig{}};
  const tools::ArmBusResult r = tools::run_arm_over_bus(
      *a.client, sim::ArmConfig{}, bus_options(closed_loop::ArmControllerKind::kJtf, 5.0));
  print("jtf over the bus, exact", r);
  EXPECT_TRUE(r.run.faults.empty()) << r.run.faults.front();
  EXPECT_EQ(r.run.ticks, 5000);
  for (double e : r.run.final_error_rad) EXPECT_LT(e, kBusDelayErrorBound_rad);
}

}  // namespace

namespace {

// Section 6 over the bus: the arm's sensors off by up to 30 % in gain and 5 N·m in offset (the
// draws of test_arm_run's seed 1), 30 s. Plain JTF (the firmware feeding back its nominally
// calibrated tau_J) keeps a steady error; the adaptive controller's falls under a third of it
// in every joint, as in the in-process run (test_arm_run), with the bus's delays in the loop.
TEST(ArmOverBus, AdaptiveJtfLearnsUncalibratedSensorsOverTheBus) {
  const sim::ArmConfig arm = closed_loop::with_sensor_errors(sim::ArmConfig{}, 0.3, 5.0, 1);
  tools::ArmBusResult jtf, adaptive;
  {
    ArmOnBus a{arm};
    jtf = tools::run_arm_over_bus(*a.client, arm,
                                  bus_options(closed_loop::ArmControllerKind::kJtf, 30.0));
  }
  {
    ArmOnBus a{arm};
    tools::ArmBusOptions o = bus_options(closed_loop::ArmControllerKind::kAdaptive, 30.0);
    o.run.gain_error = 0.3;  // alpha_hat starts at 1 / 1.3
    adaptive = tools::run_arm_over_bus(*a.client, arm, o);
  }
  print("jtf over the bus, 30 %", jtf);
  print("adaptive over the bus, 30 %", adaptive);
  ASSERT_TRUE(jtf.run.faults.empty()) << jtf.run.faults.front();
  ASSERT_TRUE(adaptive.run.faults.empty()) << adaptive.run.faults.front();
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(jtf.run.final_error_rad[i], 10.0 * kBusDelayErrorBound_rad);
    EXPECT_LT(adaptive.run.final_error_rad[i], jtf.run.final_error_rad[i] / 3.0);
  }
  for (const auto& p : adaptive.run.params)
    std::printf("joint %d %-22s %.4g (true %.4g)\n", p.joint + 1, p.name.c_str(), p.estimate,
                p.truth);
}

}  // namespace

namespace {

// A second run on the same arm starts where the first left it (held by the brakes in between):
// its trajectory is shifted to start there, so it tracks from its first period on.
TEST(ArmOverBus, ASecondRunStartsWhereTheArmIs) {
  ArmOnBus a{sim::ArmConfig{}};
  const tools::ArmBusOptions o = bus_options(closed_loop::ArmControllerKind::kJtf, 2.0);
  const tools::ArmBusResult first = tools::run_arm_over_bus(*a.client, sim::ArmConfig{}, o);
  for (int k = 0; k < 100; ++k) a.arm.tick(a.node_ports.data());  // disabled, braked
  EXPECT_TRUE(a.arm.brakes_on());
  const Eigen::VectorXd left = a.arm.arm.theta_rad();
  // 2 s into the trajectory: away from its start by more than 0.1 rad in some joint.
  EXPECT_GT((left - closed_loop::arm_reference(0.0, 3, 0.5).theta_rad).cwiseAbs().maxCoeff(), 0.1);
  const tools::ArmBusResult second = tools::run_arm_over_bus(*a.client, sim::ArmConfig{}, o);
  print("jtf, first run", first);
  print("jtf, second run", second);
  ASSERT_TRUE(second.run.faults.empty()) << second.run.faults.front();
  for (int i = 0; i < 3; ++i) EXPECT_LT(second.run.rms_error_rad[i], kBusDelayErrorBound_rad);
}

}  // namespace
