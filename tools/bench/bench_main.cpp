// Benchmarks: one full servo tick, and one plant step between ticks at 10 kHz.
#include <benchmark/benchmark.h>

#include <memory>

#include "closed_loop/rig_config.hpp"
#include "closed_loop/sim_joint.hpp"

namespace {

using jtf::closed_loop::SimJoint;

// A joint in position mode under the default config (Q = 1, 10 kHz).
std::unique_ptr<SimJoint> make_running_joint() {
  const jtf::closed_loop::RigConfig rig = jtf::closed_loop::default_rig_config();
  auto joint = std::make_unique<SimJoint>(rig.plant, rig.servo);
  joint->run_autozero();
  jtf::servo_set_mode(joint->servo, jtf::Mode::kPosition);
  for (int i = 0; i < 100; ++i) joint->tick();
  return joint;
}

// Recorded devices so that the tick alone is timed, not the plant.
struct FixedAdc final : jtf::hal::BridgeAdc {
  std::int32_t counts = 1000;
  std::int32_t read_counts() override { return counts; }
};
struct FixedEncoder final : jtf::hal::Encoder {
  std::int64_t counts = 0;
  std::int64_t read_counts() override { return counts; }
};
struct NullMotor final : jtf::hal::MotorCommand {
  float last = 0.0f;
  void command_torque(float tau) override { last = tau; }
};

void BM_ServoTick(benchmark::State& state) {
  const std::unique_ptr<SimJoint> joint = make_running_joint();
  FixedAdc adc;
  FixedEncoder encoder;
  NullMotor motor;
  jtf::hal::ServoHal hal{adc, encoder, motor};
  std::int32_t k = 0;
  for (auto _ : state) {
    adc.counts = 1000 + (k & 15);  // a changing input so nothing is folded away
    encoder.counts = k & 255;
    jtf::servo_tick(joint->servo, hal);
    benchmark::DoNotOptimize(motor.last);
    ++k;
  }
}
BENCHMARK(BM_ServoTick);

void BM_SimStep(benchmark::State& state) {
  const std::unique_ptr<SimJoint> joint = make_running_joint();
  for (auto _ : state) {
    joint->plant.advance(1.0e-4);
    benchmark::DoNotOptimize(joint->plant.theta_rotor_rad());
  }
  state.counters["x_realtime"] = benchmark::Counter(
      1.0e-4 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimStep);

}  // namespace

BENCHMARK_MAIN();
