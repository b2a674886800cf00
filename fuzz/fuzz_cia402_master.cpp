// libFuzzer target: the CiA 402 master's decoders of received frames (NMT boot-up, heartbeat,
// EMCY, SDO responses, TPDOs). The input is a sequence of frames (2 bytes id, 1 byte dlc,
// 8 bytes data) arriving on the drive bus between ticks. Invariants: no crash, no sanitizer
// report, and the master never sends a nonzero target torque unless it reports the drive
// available.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "firmware/cia402/cia402_master.hpp"
#include "hal/loopback/loopback_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static jtf::hal::loopback::LoopbackBus bus;
  static jtf::hal::loopback::Endpoint* master_port = bus.attach();
  static jtf::hal::loopback::Endpoint* drive_port = bus.attach();
  jtf::cia402::Cia402Master master(*master_port, jtf::cia402::MasterConfig{});
  master.start();
  master.command_torque(10.0f);
  for (std::size_t at = 0; at + 11 <= size; at += 11) {
    jtf::hal::CanFrame frame;
    frame.id = static_cast<std::uint32_t>(data[at] | (data[at + 1] << 8)) & 0x7FFu;
    frame.dlc = static_cast<std::uint8_t>(data[at + 2] % 9);
    std::memcpy(frame.data, data + at + 3, 8);
    drive_port->send(frame);
    master.tick();
    jtf::hal::CanFrame sent;
    while (drive_port->receive(sent) == jtf::hal::CanStatus::kOk) {
    }
    if (master.last_target_torque() != 0 && !master.available()) std::abort();
  }
  return 0;
}
