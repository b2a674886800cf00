// The CiA 402 master (firmware/cia402) and the simulated drive (sim/cia402) on the in-process
// bus: frames byte by byte against CiA 301 / CiA 402, the bring-up, faults, quick stop, the
// heartbeat consumer, and the servo core closed through the drive.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "firmware/cia402/canopen_frames.hpp"
#include "firmware/cia402/cia402_master.hpp"
#include "firmware/cia402/cia402_state.hpp"
#include "firmware/cia402/sdo_client.hpp"
#include "firmware/servo.hpp"
#include "hal/loopback/loopback_bus.hpp"
#include "hal/sim/sim_hal.hpp"
#include "sim/cia402/drive_power.hpp"
#include "sim/cia402/sim_drive.hpp"
#include "sim/plant.hpp"
#include "sim/rig_config.hpp"

namespace {

using namespace jtf;
using namespace jtf::canopen;
using jtf::cia402::Cia402Master;
using jtf::cia402::DriveRequest;
using jtf::cia402::MasterConfig;
using jtf::cia402::MasterPhase;
using jtf::cia402::PowerState;
using jtf::hal::CanFrame;
using jtf::hal::CanStatus;
using jtf::hal::loopback::Endpoint;
using jtf::hal::loopback::LoopbackBus;
using jtf::sim::cia402::SimCia402Drive;
using jtf::sim::cia402::SimDriveConfig;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 1.0e-4;  // the servo rate of the default rig: 10 kHz

void expect_frame(const CanFrame& f, std::uint32_t id, std::initializer_list<int> bytes) {
  EXPECT_EQ(f.id, id);
  EXPECT_FALSE(f.extended);
  EXPECT_FALSE(f.rtr);
  ASSERT_EQ(f.dlc, bytes.size()) << "id 0x" << std::hex << id;
  int i = 0;
  for (int b : bytes) {
    EXPECT_EQ(f.data[i], b) << "byte " << i << " of id 0x" << std::hex << id;
    ++i;
  }
}

std::vector<CanFrame> drain(Endpoint& e) {
  std::vector<CanFrame> out;
  CanFrame f;
  while (e.receive(f) == CanStatus::kOk) out.push_back(f);
  return out;
}

CanFrame make_frame(std::uint32_t id, std::initializer_list<int> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  int i = 0;
  for (int b : bytes) f.data[i++] = static_cast<std::uint8_t>(b);
  return f;
}

// ---- frames -----------------------------------------------------------------------------------

TEST(CanopenFrames, NmtSyncHeartbeatAndEmcy) {
  expect_frame(nmt_frame(NmtCommand::kStart, 5), 0x000, {0x01, 0x05});
  expect_frame(nmt_frame(NmtCommand::kResetNode, 5), 0x000, {0x81, 0x05});
  expect_frame(nmt_frame(NmtCommand::kEnterPreOperational, 0), 0x000, {0x80, 0x00});
  expect_frame(sync_frame(), 0x080, {});
  expect_frame(heartbeat_frame(5, NmtState::kOperational), 0x705, {0x05});
  expect_frame(heartbeat_frame(5, NmtState::kBootUp), 0x705, {0x00});
  expect_frame(emcy_frame(5, 0x2310, 0x01), 0x085, {0x10, 0x23, 0x01, 0, 0, 0, 0, 0});

  NmtCommand c;
  std::uint8_t node = 0;
  ASSERT_TRUE(decode_nmt(make_frame(0x000, {0x82, 0x07}), c, node));
  EXPECT_EQ(c, NmtCommand::kResetCommunication);
  EXPECT_EQ(node, 7);
  EXPECT_FALSE(decode_nmt(make_frame(0x000, {0x03, 0x07}), c, node));  // no such command
  NmtState s;
  ASSERT_TRUE(decode_heartbeat(make_frame(0x705, {0x7F}), 5, s));
  EXPECT_EQ(s, NmtState::kPreOperational);
  EXPECT_FALSE(decode_heartbeat(make_frame(0x706, {0x05}), 5, s));  // another node
  EXPECT_FALSE(decode_heartbeat(make_frame(0x705, {0x33}), 5, s));  // no such state
  EXPECT_TRUE(is_sync(sync_frame()));
}

// 12.5 N·m of a 50 N·m rated motor is 250 per mille: 0x00FA, little endian after the
// controlword.
TEST(CanopenFrames, RpdoCarriesControlwordAndPerMilleTorque) {
  EXPECT_EQ(torque_to_per_mille(12.5f, 50.0f), 250);
  expect_frame(encode_rpdo1(1, {0x000F, torque_to_per_mille(12.5f, 50.0f)}), 0x201,
               {0x0F, 0x00, 0xFA, 0x00});
  expect_frame(encode_rpdo1(3, {0x0006, torque_to_per_mille(-12.5f, 50.0f)}), 0x203,
               {0x06, 0x00, 0x06, 0xFF});  // -250 = 0xFF06
  EXPECT_EQ(torque_to_per_mille(0.026f, 50.0f), 1);    // 0.52 per mille rounds up
  EXPECT_EQ(torque_to_per_mille(0.024f, 50.0f), 0);    // 0.48 rounds down
  EXPECT_EQ(torque_to_per_mille(-0.026f, 50.0f), -1);
  EXPECT_EQ(torque_to_per_mille(1.0e6f, 50.0f), 32767);  // clamped to INT16
  EXPECT_EQ(torque_to_per_mille(-1.0e6f, 50.0f), -32768);
  EXPECT_EQ(torque_to_per_mille(INFINITY, 50.0f), 32767);
  EXPECT_EQ(torque_to_per_mille(NAN, 50.0f), 0);
  EXPECT_EQ(torque_to_per_mille(1.0f, 0.0f), 0);         // no rated torque yet
  EXPECT_FLOAT_EQ(per_mille_to_torque(-250, 50.0f), -12.5f);

  Rpdo1 r;
  ASSERT_TRUE(decode_rpdo1(make_frame(0x201, {0x80, 0x00, 0x00, 0x80}), 1, r));
  EXPECT_EQ(r.controlword, 0x0080);
  EXPECT_EQ(r.target_torque, -32768);
  EXPECT_FALSE(decode_rpdo1(make_frame(0x201, {0x80, 0x00, 0x00}), 1, r));  // wrong length
}

TEST(CanopenFrames, TpdosDecodeStatusPositionTorqueAndVelocity) {
  Tpdo1 t;
  // statusword 0x0237, position 0x12345678, torque -1000 per mille (0xFC18).
  ASSERT_TRUE(decode_tpdo1(make_frame(0x181, {0x37, 0x02, 0x78, 0x56, 0x34, 0x12, 0x18, 0xFC}), 1, t));
  EXPECT_EQ(t.statusword, 0x0237);
  EXPECT_EQ(t.position_actual, 0x12345678);
  EXPECT_EQ(t.torque_actual, -1000);
  ASSERT_TRUE(decode_tpdo1(make_frame(0x181, {0x18, 0x02, 0xFF, 0xFF, 0xFF, 0xFF, 0x01, 0x00}), 1, t));
  EXPECT_EQ(t.position_actual, -1);
  EXPECT_EQ(t.torque_actual, 1);
  EXPECT_FALSE(decode_tpdo1(make_frame(0x182, {0, 0, 0, 0, 0, 0, 0, 0}), 1, t));  // node 2
  EXPECT_FALSE(decode_tpdo1(make_frame(0x181, {0, 0, 0, 0, 0, 0}), 1, t));        // 6 bytes
  expect_frame(encode_tpdo1(1, {0x0237, 0x12345678, -1000}), 0x181,
               {0x37, 0x02, 0x78, 0x56, 0x34, 0x12, 0x18, 0xFC});

  Tpdo2 v;
  ASSERT_TRUE(decode_tpdo2(make_frame(0x281, {0x00, 0x00, 0x10, 0x00}), 1, v));
  EXPECT_EQ(v.velocity_actual, 1 << 20);  // one revolution per second at 2^20 increments
  ASSERT_TRUE(decode_tpdo2(make_frame(0x281, {0x00, 0x00, 0xF0, 0xFF}), 1, v));
  EXPECT_EQ(v.velocity_actual, -(1 << 20));
  expect_frame(encode_tpdo2(1, {-(1 << 20)}), 0x281, {0x00, 0x00, 0xF0, 0xFF});
}

TEST(CanopenFrames, SdoExpeditedRequestsResponsesAndAbort) {
  // Download 0x6060:00 = 10 (INT8): 0x2F; 0x1017:00 = 10 ms (UINT16): 0x2B; 4 bytes: 0x23.
  expect_frame(sdo_download_request(1, 0x6060, 0, 10, 1), 0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0});
  expect_frame(sdo_download_request(1, 0x1017, 0, 10, 2), 0x601, {0x2B, 0x17, 0x10, 0x00, 0x0A, 0, 0, 0});
  expect_frame(sdo_download_request(2, 0x6076, 0, 0x0000C350, 4), 0x602,
               {0x23, 0x76, 0x60, 0x00, 0x50, 0xC3, 0x00, 0x00});
  expect_frame(sdo_upload_request(1, 0x6061, 0), 0x601, {0x40, 0x61, 0x60, 0x00, 0, 0, 0, 0});
  expect_frame(sdo_download_response(1, 0x6060, 0), 0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0});
  expect_frame(sdo_upload_response(1, 0x6061, 0, 10, 1), 0x581, {0x4F, 0x61, 0x60, 0x00, 0x0A, 0, 0, 0});
  expect_frame(sdo_upload_response(1, 0x6041, 0, 0x0237, 2), 0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0});
  expect_frame(sdo_upload_response(1, 0x6076, 0, 50000, 4), 0x581,
               {0x43, 0x76, 0x60, 0x00, 0x50, 0xC3, 0x00, 0x00});
  expect_frame(sdo_abort(0x581, 0x2000, 0, kAbortNoObject), 0x581,
               {0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06});

  SdoMessage m;
  ASSERT_TRUE(decode_sdo_request(sdo_download_request(1, 0x1017, 0, 0xABCD, 2), 1, m));
  EXPECT_EQ(m.kind, SdoKind::kDownload);
  EXPECT_EQ(m.index, 0x1017);
  EXPECT_EQ(m.size, 2);
  EXPECT_EQ(m.value, 0xABCDu);
  ASSERT_TRUE(decode_sdo_request(sdo_upload_request(1, 0x6061, 0), 1, m));
  EXPECT_EQ(m.kind, SdoKind::kUpload);
  ASSERT_TRUE(decode_sdo_response(make_frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x0A, 0xEE, 0xEE, 0xEE}), 1, m));
  EXPECT_EQ(m.kind, SdoKind::kUploadResponse);
  EXPECT_EQ(m.size, 1);
  EXPECT_EQ(m.value, 10u);  // the unused bytes are not data
  ASSERT_TRUE(decode_sdo_response(make_frame(0x581, {0x42, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}), 1, m));
  EXPECT_EQ(m.kind, SdoKind::kUploadResponse);  // expedited, size not indicated: 4 bytes
  EXPECT_EQ(m.value, 0x00020192u);
  ASSERT_TRUE(decode_sdo_response(make_frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}), 1, m));
  EXPECT_EQ(m.kind, SdoKind::kAbort);
  EXPECT_EQ(m.abort_code, kAbortValueRange);
  ASSERT_TRUE(decode_sdo_response(make_frame(0x581, {0x41, 0x08, 0x10, 0x00, 0x20, 0, 0, 0}), 1, m));
  EXPECT_EQ(m.kind, SdoKind::kUnsupported);  // segmented upload: not supported
  EXPECT_FALSE(decode_sdo_response(make_frame(0x581, {0x60, 0x60, 0x60, 0x00}), 1, m));  // DLC 4
  EXPECT_FALSE(decode_sdo_response(sdo_upload_request(1, 0x6061, 0), 1, m));  // 0x601, not 0x581
}

// ---- SDO client against a hand-played server ----------------------------------------------------

struct SdoBench {
  LoopbackBus bus;
  Endpoint* client_ep = bus.attach();
  Endpoint* server = bus.attach();
  SdoClient client;
  SdoBench() { client.configure(1, 5); }
};

TEST(SdoClient, DownloadAndUploadRoundTrips) {
  SdoBench b;
  ASSERT_TRUE(b.client.download(*b.client_ep, 0x6060, 0, 10, 1));
  EXPECT_FALSE(b.client.upload(*b.client_ep, 0x6061, 0));  // one transfer at a time
  auto sent = drain(*b.server);
  ASSERT_EQ(sent.size(), 1u);
  expect_frame(sent[0], 0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0});
  CanFrame f;
  // A response for another object is stale: ignored, still waiting.
  b.server->send(sdo_download_response(1, 0x1017, 0));
  ASSERT_EQ(b.client_ep->receive(f), CanStatus::kOk);
  EXPECT_TRUE(b.client.on_frame(*b.client_ep, f));
  EXPECT_EQ(b.client.status(), SdoStatus::kBusy);
  b.server->send(sdo_download_response(1, 0x6060, 0));
  ASSERT_EQ(b.client_ep->receive(f), CanStatus::kOk);
  EXPECT_TRUE(b.client.on_frame(*b.client_ep, f));
  EXPECT_EQ(b.client.status(), SdoStatus::kDone);
  b.client.acknowledge();

  ASSERT_TRUE(b.client.upload(*b.client_ep, 0x6076, 0));
  sent = drain(*b.server);
  ASSERT_EQ(sent.size(), 1u);
  expect_frame(sent[0], 0x601, {0x40, 0x76, 0x60, 0x00, 0, 0, 0, 0});
  b.server->send(sdo_upload_response(1, 0x6076, 0, 50000, 4));
  ASSERT_EQ(b.client_ep->receive(f), CanStatus::kOk);
  EXPECT_FALSE(b.client.on_frame(*b.client_ep, heartbeat_frame(1, NmtState::kOperational)));
  EXPECT_TRUE(b.client.on_frame(*b.client_ep, f));
  EXPECT_EQ(b.client.status(), SdoStatus::kDone);
  EXPECT_EQ(b.client.value(), 50000u);
  EXPECT_EQ(b.client.size(), 4);
}

TEST(SdoClient, ReportsTheServersAbortCode) {
  SdoBench b;
  ASSERT_TRUE(b.client.download(*b.client_ep, 0x6060, 0, 4, 1));
  drain(*b.server);
  b.server->send(sdo_abort(0x581, 0x6060, 0, kAbortValueRange));
  CanFrame f;
  ASSERT_EQ(b.client_ep->receive(f), CanStatus::kOk);
  EXPECT_TRUE(b.client.on_frame(*b.client_ep, f));
  EXPECT_EQ(b.client.status(), SdoStatus::kAborted);
  EXPECT_EQ(b.client.abort_code(), 0x06090030u);
  EXPECT_EQ(b.client.index(), 0x6060);
  EXPECT_TRUE(drain(*b.server).empty());  // the server aborted: the client says nothing
}

TEST(SdoClient, TimesOutAfterTheConfiguredTicksAndAbortsTheTransfer) {
  SdoBench b;  // timeout 5 ticks
  ASSERT_TRUE(b.client.upload(*b.client_ep, 0x6061, 0));
  drain(*b.server);
  for (int i = 0; i < 4; ++i) b.client.tick(*b.client_ep);
  EXPECT_EQ(b.client.status(), SdoStatus::kBusy);
  b.client.tick(*b.client_ep);
  EXPECT_EQ(b.client.status(), SdoStatus::kTimedOut);
  EXPECT_EQ(b.client.abort_code(), kAbortTimeout);
  const auto sent = drain(*b.server);
  ASSERT_EQ(sent.size(), 1u);  // abort 0x05040000 "SDO protocol timed out" to the server
  expect_frame(sent[0], 0x601, {0x80, 0x61, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05});
}

// ---- the power state machine --------------------------------------------------------------------

TEST(Cia402State, StatuswordDecodesEveryState) {
  using cia402::decode_statusword;
  // The table's minimal patterns and a real drive's values (bit 4 voltage, bit 9 remote, ...).
  EXPECT_EQ(decode_statusword(0x0000), PowerState::kNotReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0040), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(decode_statusword(0x0250), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(decode_statusword(0x0021), PowerState::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0231), PowerState::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0023), PowerState::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0233), PowerState::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0027), PowerState::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x1637), PowerState::kOperationEnabled);  // + target reached etc.
  EXPECT_EQ(decode_statusword(0x0007), PowerState::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x0217), PowerState::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x000F), PowerState::kFaultReactionActive);
  EXPECT_EQ(decode_statusword(0x021F), PowerState::kFaultReactionActive);
  EXPECT_EQ(decode_statusword(0x0008), PowerState::kFault);
  EXPECT_EQ(decode_statusword(0x0218), PowerState::kFault);
  EXPECT_EQ(decode_statusword(0x0001), PowerState::kNotReadyToSwitchOn);  // bit 5 missing: no state
}

TEST(Cia402State, ControlwordSequenceTowardEachRequest) {
  using cia402::controlword_for;
  const auto en = DriveRequest::kOperationEnabled;
  EXPECT_EQ(controlword_for(PowerState::kSwitchOnDisabled, en), 0x06);  // shutdown
  EXPECT_EQ(controlword_for(PowerState::kReadyToSwitchOn, en), 0x07);   // switch on
  EXPECT_EQ(controlword_for(PowerState::kSwitchedOn, en), 0x0F);        // enable operation
  EXPECT_EQ(controlword_for(PowerState::kOperationEnabled, en), 0x0F);
  EXPECT_EQ(controlword_for(PowerState::kQuickStopActive, en), 0x0F);   // T16
  EXPECT_EQ(controlword_for(PowerState::kFault, en), 0x00);             // bit 7 low before a reset
  EXPECT_EQ(controlword_for(PowerState::kOperationEnabled, DriveRequest::kSwitchedOn), 0x07);
  EXPECT_EQ(controlword_for(PowerState::kOperationEnabled, DriveRequest::kQuickStop), 0x02);
  EXPECT_EQ(controlword_for(PowerState::kOperationEnabled, DriveRequest::kVoltageDisabled), 0x00);
}

TEST(SimDrivePower, FaultResetNeedsARisingEdgeOfBit7) {
  sim::cia402::DrivePowerMachine p;
  p.reset();
  p.step();
  EXPECT_EQ(p.statusword(), 0x0250);
  p.raise_fault(1);
  EXPECT_EQ(p.statusword(), 0x021F);
  p.step();
  EXPECT_EQ(p.statusword(), 0x0218);
  p.on_controlword(0x0080);  // the previous controlword (none: 0) had bit 7 low: an edge
  EXPECT_EQ(p.state(), PowerState::kSwitchOnDisabled);
  p.raise_fault(0);
  p.step();
  EXPECT_FALSE(p.on_controlword(0x0080));  // bit 7 still high: no edge
  EXPECT_EQ(p.state(), PowerState::kFault);
  EXPECT_FALSE(p.on_controlword(0x0000));
  EXPECT_TRUE(p.on_controlword(0x0080));
  EXPECT_EQ(p.state(), PowerState::kSwitchOnDisabled);
}

// ---- the master against a hand-played drive -----------------------------------------------------

struct ScriptBench {
  LoopbackBus bus;
  Endpoint* master_ep = bus.attach();
  Endpoint* drive = bus.attach();
  MasterConfig config;
  Cia402Master master{*master_ep, config};
  std::vector<CanFrame> tick() {
    master.tick();
    return drain(*drive);
  }
  // Answers the SDO the master just sent with `reply`, ticks, returns what the master sends.
  std::vector<CanFrame> reply(const CanFrame& reply) {
    drive->send(reply);
    return tick();
  }
};

// Every frame of the bring-up, as the master sends it: reset node, the five set-up SDOs,
// NMT start, then RPDO + SYNC with the controlword following the statusword.
TEST(Cia402Master, BringUpFramesByteByByte) {
  ScriptBench b;
  b.master.start();
  auto out = b.tick();
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x000, {0x81, 0x01});  // NMT reset node 1
  out = b.tick();
  EXPECT_TRUE(out.empty());                   // waiting for the boot-up
  out = b.reply(heartbeat_frame(1, NmtState::kBootUp));
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x601, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0});  // upload 0x1000
  out = b.reply(sdo_upload_response(1, 0x1000, 0, 0x00020192, 4));
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x601, {0x2B, 0x17, 0x10, 0x00, 0x0A, 0x00, 0, 0});  // 0x1017 = 10 ms
  out = b.reply(sdo_download_response(1, 0x1017, 0));
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0});  // 0x6060 = 10 (CST)
  out = b.reply(sdo_download_response(1, 0x6060, 0));
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x601, {0x40, 0x61, 0x60, 0x00, 0, 0, 0, 0});  // upload 0x6061
  out = b.reply(sdo_upload_response(1, 0x6061, 0, 10, 1));
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x601, {0x40, 0x76, 0x60, 0x00, 0, 0, 0, 0});  // upload 0x6076
  out = b.reply(sdo_upload_response(1, 0x6076, 0, 50000, 4));        // 50 N·m
  ASSERT_EQ(out.size(), 3u);
  expect_frame(out[0], 0x000, {0x01, 0x01});                          // NMT start node 1
  expect_frame(out[1], 0x201, {0x00, 0x00, 0x00, 0x00});              // RPDO: disable voltage
  expect_frame(out[2], 0x080, {});                                    // SYNC
  EXPECT_FLOAT_EQ(b.master.rated_torque_Nm(), 50.0f);
  EXPECT_EQ(b.master.phase(), MasterPhase::kStart);

  b.master.command_torque(12.5f);
  const std::uint16_t statuswords[] = {0x0250, 0x0231, 0x0233, 0x0237};
  const int controlwords[] = {0x06, 0x07, 0x0F, 0x0F};
  for (int i = 0; i < 4; ++i) {
    b.drive->send(encode_tpdo1(1, {statuswords[i], 0, 0}));
    out = b.tick();
    ASSERT_EQ(out.size(), 2u);
    // Torque passes only once the statusword shows operation enabled: 250 = 0x00FA.
    const int torque_lo = i == 3 ? 0xFA : 0x00;
    expect_frame(out[0], 0x201, {controlwords[i], 0x00, torque_lo, 0x00});
    expect_frame(out[1], 0x080, {});
  }
  EXPECT_TRUE(b.master.available());
  EXPECT_EQ(b.master.faults(), 0);
}

// Brings the scripted master through the boot-up and the first `steps` set-up SDOs.
void script_to_setup_step(ScriptBench& b, int steps) {
  b.master.start();
  b.tick();
  b.reply(heartbeat_frame(1, NmtState::kBootUp));
  const CanFrame answers[] = {sdo_upload_response(1, 0x1000, 0, 0x00020192, 4),
                              sdo_download_response(1, 0x1017, 0),
                              sdo_download_response(1, 0x6060, 0),
                              sdo_upload_response(1, 0x6061, 0, 10, 1)};
  for (int i = 0; i < steps; ++i) b.reply(answers[i]);
}

TEST(Cia402Master, SetupAbortIsReportedWithItsCode) {
  ScriptBench b;
  script_to_setup_step(b, 2);  // the master now writes 0x6060
  auto out = b.reply(sdo_abort(0x581, 0x6060, 0, kAbortValueRange));
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(b.master.phase(), MasterPhase::kFault);
  EXPECT_EQ(b.master.faults(), cia402::kMasterFaultSdo);
  EXPECT_EQ(b.master.sdo_abort_code(), 0x06090030u);
  EXPECT_EQ(b.master.sdo_abort_index(), 0x6060);
  EXPECT_FALSE(b.master.available());
}

TEST(Cia402Master, SetupSdoTimeoutAbortsWith05040000) {
  ScriptBench b;
  b.config.sdo_timeout_ticks = 50;
  Cia402Master master(*b.master_ep, b.config);
  master.start();
  master.tick();
  b.drive->send(heartbeat_frame(1, NmtState::kBootUp));
  master.tick();  // upload 0x1000 sent
  drain(*b.drive);
  for (int i = 0; i < 49; ++i) master.tick();
  EXPECT_EQ(master.phase(), MasterPhase::kConfigure);
  EXPECT_TRUE(drain(*b.drive).empty());
  master.tick();  // the 50th tick without a response
  EXPECT_EQ(master.faults(), cia402::kMasterFaultSdo);
  EXPECT_EQ(master.sdo_abort_code(), kAbortTimeout);
  EXPECT_EQ(master.sdo_abort_index(), 0x1000);
  const auto out = drain(*b.drive);
  ASSERT_EQ(out.size(), 1u);
  expect_frame(out[0], 0x601, {0x80, 0x00, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05});
}

TEST(Cia402Master, WrongModeDisplayOrNoBootUpFail) {
  {
    ScriptBench b;
    script_to_setup_step(b, 3);  // the master now reads 0x6061
    b.reply(sdo_upload_response(1, 0x6061, 0, 8, 1));  // CSP, not CST
    EXPECT_EQ(b.master.faults(), cia402::kMasterFaultMode);
  }
  {
    ScriptBench b;
    b.master.start();
    for (std::uint32_t i = 0; i <= b.config.response_timeout_ticks + 1; ++i) b.tick();
    EXPECT_EQ(b.master.faults(), cia402::kMasterFaultBootTimeout);
  }
}

// At most max_rx_frames_per_tick (16) frames are taken in per tick; the rest wait.
TEST(Cia402Master, TakesInABoundedNumberOfFramesPerTick) {
  ScriptBench b;
  b.master.start();
  b.tick();  // reset node sent
  for (int i = 0; i < 40; ++i) b.drive->send(heartbeat_frame(1, NmtState::kPreOperational));
  b.tick();
  EXPECT_EQ(b.master_ep->pending(), 40u - 16u);
  b.tick();
  EXPECT_EQ(b.master_ep->pending(), 40u - 32u);
}

// A CAN controller that has gone bus-off: the master reports it instead of retrying forever.
class BusOffBus final : public hal::CanBus {
 public:
  CanStatus send(const CanFrame&) override { return CanStatus::kBusOff; }
  CanStatus receive(CanFrame&) override { return CanStatus::kEmpty; }
};

TEST(Cia402Master, BusOffIsAFault) {
  BusOffBus bus;
  Cia402Master master(bus, MasterConfig{});
  master.start();
  master.tick();
  EXPECT_EQ(master.faults(), cia402::kMasterFaultBusOff);
  EXPECT_EQ(master.phase(), MasterPhase::kFault);
}

// ---- master + simulated drive on one bus ----------------------------------------------------------

struct DriveBench {
  explicit DriveBench(const sim::PlantConfig& pc = sim::default_rig_config().plant,
                      const MasterConfig& mc = MasterConfig{},
                      const SimDriveConfig& dc = SimDriveConfig{})
      : plant(pc), master(*master_ep, mc), drive(*drive_ep, plant, dc) {}
  sim::Plant plant;
  LoopbackBus bus;
  Endpoint* master_ep = bus.attach();
  Endpoint* drive_ep = bus.attach();
  Endpoint* spy = bus.attach();
  Cia402Master master;
  SimCia402Drive drive;
  std::vector<CanFrame> seen;  // every frame on the bus, in order

  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      master.tick();
      drive.tick(kDt);
      plant.advance(kDt);
      for (const CanFrame& f : drain(*spy)) seen.push_back(f);
    }
  }
  // Ticks until the master is available; returns the ticks taken (or -1).
  int bring_up(int max_ticks) {
    master.start();
    for (int k = 1; k <= max_ticks; ++k) {
      step();
      if (master.available()) return k;
    }
    return -1;
  }
  std::vector<std::uint16_t> controlwords() const {  // distinct successive RPDO controlwords
    std::vector<std::uint16_t> cw;
    Rpdo1 r;
    for (const CanFrame& f : seen)
      if (decode_rpdo1(f, 1, r) && (cw.empty() || cw.back() != r.controlword))
        cw.push_back(r.controlword);
    return cw;
  }
};

// Reset (1 tick), boot-up (1), five SDO round trips (5), NMT start and the first TPDO (1), then
// one tick per transition 0x06, 0x07, 0x0F and one for the statusword to show it: 11 ticks
// (1.1 ms at 10 kHz); the bound leaves room for a slower drive.
TEST(MasterWithSimDrive, BringsTheDriveToOperationEnabledInCst) {
  DriveBench b;
  const int ticks = b.bring_up(50);
  ASSERT_GT(ticks, 0) << cia402::to_string(b.master.phase());
  EXPECT_LE(ticks, 12);
  EXPECT_EQ(b.drive.nmt_state(), NmtState::kOperational);
  EXPECT_EQ(b.drive.power_state(), PowerState::kOperationEnabled);
  EXPECT_EQ(b.drive.mode_of_operation(), kModeCyclicSyncTorque);
  EXPECT_EQ(b.drive.heartbeat_ms(), 10);
  EXPECT_FLOAT_EQ(b.master.rated_torque_Nm(), 50.0f);
  EXPECT_EQ(b.master.statusword(), 0x0237);
  const std::vector<std::uint16_t> expected{0x00, 0x06, 0x07, 0x0F};
  EXPECT_EQ(b.controlwords(), expected);

  // Running: heartbeats every 10 ms and no fault over 0.2 s.
  b.step(2000);
  EXPECT_TRUE(b.master.available());
  EXPECT_EQ(b.master.faults(), 0);
  EXPECT_EQ(b.master.drive_nmt_state(), NmtState::kOperational);
  int heartbeats = 0;
  for (const CanFrame& f : b.seen)
    if (f.id == 0x701 && f.data[0] == 0x05) ++heartbeats;
  EXPECT_NEAR(heartbeats, 20, 1);
}

TEST(MasterWithSimDrive, TorqueCommandReachesThePlantAndActualsComeBack) {
  DriveBench b;
  ASSERT_GT(b.bring_up(50), 0);
  b.master.command_torque(12.5f);
  b.seen.clear();
  b.step();
  expect_frame(b.seen.at(0), 0x201, {0x0F, 0x00, 0xFA, 0x00});
  EXPECT_EQ(b.drive.target_torque(), 250);
  EXPECT_DOUBLE_EQ(b.drive.motor_command_Nm(), 12.5);
  b.step(3000);  // 0.3 s: H(s) has settled to H(0) 12.5 = 11.96 N·m; the rotor turns
  EXPECT_NEAR(b.master.torque_actual_Nm(), 12.5 * 578.0 / 604.0, 0.1);
  const double counts_per_rad = (1 << 20) / (2.0 * kPi);
  // The encoder lags the plant by two ticks (the drive samples before the plant advances, the
  // master takes the TPDO in at its next tick), plus the count's floor.
  EXPECT_NEAR(static_cast<double>(b.master.read_counts()),
              b.plant.theta_rotor_rad() * counts_per_rad,
              2.0 * std::fabs(b.plant.omega_rotor_rad_s()) * counts_per_rad * kDt + 1.0);
  EXPECT_GT(b.master.read_counts(), 0);
  EXPECT_NEAR(b.master.velocity_counts_s(), b.plant.omega_rotor_rad_s() * counts_per_rad,
              std::fabs(b.plant.omega_rotor_rad_s()) * counts_per_rad * 0.01 + 1.0);
}

TEST(MasterWithSimDrive, PositionActualIsExtendedAcrossTheInt32WrapAround) {
  DriveBench b;
  ASSERT_GT(b.bring_up(50), 0);
  // The drive goes quiet; the spy plays its TPDO1 across the wrap-around.
  b.spy->send(encode_tpdo1(1, {0x0237, 0x7FFFFFF0, 0}));
  b.master.tick();
  const std::int64_t before = b.master.read_counts();
  b.spy->send(encode_tpdo1(1, {0x0237, static_cast<std::int32_t>(0x80000010u), 0}));
  b.master.tick();
  EXPECT_EQ(b.master.read_counts() - before, 0x20);
  EXPECT_EQ(b.master.read_counts(), std::int64_t{0x7FFFFFF0} + 0x20);
}

TEST(MasterWithSimDrive, DriveFaultIsReportedZeroCommandedAndFaultResetRecovers) {
  DriveBench b;
  ASSERT_GT(b.bring_up(50), 0);
  b.master.command_torque(12.5f);
  b.step(10);
  b.drive.set_fault();
  b.seen.clear();
  b.step(2);
  EXPECT_EQ(b.master.faults(), cia402::kMasterFaultDrive);
  EXPECT_STREQ(cia402::master_fault_name(b.master.faults()), "drive fault");
  EXPECT_FALSE(b.master.available());
  EXPECT_EQ(b.master.last_emcy_code(), 0x2310);
  EXPECT_EQ(b.master.last_target_torque(), 0);
  EXPECT_EQ(b.master.last_controlword(), 0x00);
  EXPECT_EQ(b.drive.motor_command_Nm(), 0.0);
  b.step(20);
  EXPECT_EQ(b.master.power_state(), PowerState::kFault);
  EXPECT_EQ(b.master.statusword(), 0x0218);
  EXPECT_EQ(b.master.faults(), cia402::kMasterFaultDrive);  // latched until reset

  b.seen.clear();
  b.master.fault_reset();
  for (int k = 0; k < 20 && !b.master.available(); ++k) b.step();
  EXPECT_TRUE(b.master.available());
  EXPECT_EQ(b.master.faults(), 0);
  EXPECT_EQ(b.master.last_emcy_code(), 0x0000);  // the drive's EMCY "error reset"
  // The rising edge of bit 7 (0x00 -> 0x80), then the enable sequence again.
  const std::vector<std::uint16_t> expected{0x80, 0x06, 0x07, 0x0F};
  EXPECT_EQ(b.controlwords(), expected);
  b.step();
  EXPECT_EQ(b.drive.target_torque(), 250);
}

// Without gravity (the link would otherwise swing down under the brake), the quick stop's
// damping 20 N·m s/rad (through H(0) = 0.957) plus the 8 N·m s/rad bearing on rotor + link
// (1.6 kg m^2) slows the joint at (19.1 + 8) / 1.6 = 17 /s; the actuator H(s) keeps delivering
// the previous 20 N·m for its ~0.1 s response, so after 0.5 s the speed is below
// e^(-17 * 0.4) = 1.1e-3 of its start, taken as 1 % to leave the transient room.
TEST(MasterWithSimDrive, QuickStopAndDisable) {
  sim::PlantConfig no_gravity = sim::default_rig_config().plant;
  no_gravity.gravity_m_s2 = 0.0;
  DriveBench b(no_gravity);
  ASSERT_GT(b.bring_up(50), 0);
  b.master.command_torque(20.0f);
  b.step(2000);  // 0.2 s: the rotor is turning
  const double omega0 = b.plant.omega_rotor_rad_s();
  ASSERT_GT(omega0, 0.5);
  b.master.request(DriveRequest::kQuickStop);
  b.seen.clear();
  b.step(2);
  EXPECT_EQ(b.controlwords(), std::vector<std::uint16_t>{0x02});
  EXPECT_EQ(b.master.power_state(), PowerState::kQuickStopActive);
  EXPECT_EQ(b.master.statusword(), 0x0217);
  EXPECT_FALSE(b.master.available());
  EXPECT_EQ(b.master.faults(), 0);  // a quick stop is not a fault
  EXPECT_EQ(b.master.last_target_torque(), 0);
  // The drive brakes: tau_Md = -20 N·m s/rad times the rotor speed.
  EXPECT_NEAR(b.drive.motor_command_Nm(), -20.0 * b.plant.omega_rotor_rad_s(), 0.5);
  b.step(5000);
  EXPECT_LT(std::fabs(b.plant.omega_rotor_rad_s()), 1.0e-2 * omega0);

  b.master.request(DriveRequest::kOperationEnabled);  // T16 back to operation enabled
  b.step(2);
  EXPECT_TRUE(b.master.available());
  b.master.request(DriveRequest::kSwitchedOn);  // disable operation
  b.step(2);
  EXPECT_EQ(b.drive.power_state(), PowerState::kSwitchedOn);
  EXPECT_EQ(b.drive.motor_command_Nm(), 0.0);
  b.master.request(DriveRequest::kVoltageDisabled);
  b.step(2);
  EXPECT_EQ(b.drive.power_state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(b.master.faults(), 0);
}

// Heartbeat every 10 ms, consumer time 250 ticks (25 ms): silence is a master fault between
// 250 ticks after the last heartbeat and 100 ticks (one period) later.
TEST(MasterWithSimDrive, HeartbeatTimeoutFaultsTheMaster) {
  DriveBench b;
  ASSERT_GT(b.bring_up(50), 0);
  b.step(500);
  b.master.command_torque(5.0f);
  b.drive.stop_heartbeat();
  int k = 0;
  while (b.master.faults() == 0 && k < 1000) {
    b.step();
    ++k;
  }
  EXPECT_EQ(b.master.faults(), cia402::kMasterFaultHeartbeat);
  EXPECT_GE(k, 250 - 100);
  EXPECT_LE(k, 251);
  EXPECT_EQ(b.master.phase(), MasterPhase::kFault);
  EXPECT_FALSE(b.master.available());
  b.step();
  EXPECT_EQ(b.master.last_controlword(), 0x00);  // disable voltage to a drive that may listen
  EXPECT_EQ(b.master.last_target_torque(), 0);
  EXPECT_EQ(b.drive.motor_command_Nm(), 0.0);

  // The heartbeat is back: fault_reset() runs the whole bring-up again.
  b.drive.stop_heartbeat(false);
  b.master.fault_reset();
  for (int i = 0; i < 50 && !b.master.available(); ++i) b.step();
  EXPECT_TRUE(b.master.available());
  EXPECT_EQ(b.drive.boot_ups(), 3u);  // power-on, the first and the second reset node
}

// A drive that stops answering SYNC (its heartbeat would take 25 ms to tell): TPDO1 missing
// for pdo_timeout_ticks (10) ticks in a row faults the master, so the servo never runs on a
// stale encoder for more than 1 ms.
TEST(MasterWithSimDrive, MissingTpdosFaultTheMaster) {
  DriveBench b;
  ASSERT_GT(b.bring_up(50), 0);
  b.master.tick();  // takes in the drive's last TPDOs
  for (int i = 0; i < 9; ++i) b.master.tick();
  EXPECT_EQ(b.master.faults(), 0);
  b.master.tick();
  EXPECT_EQ(b.master.faults(), cia402::kMasterFaultPdoTimeout);
  EXPECT_FALSE(b.master.available());
}

TEST(MasterWithSimDrive, ADriveThatRebootsIsAFault) {
  DriveBench b;
  ASSERT_GT(b.bring_up(50), 0);
  b.spy->send(nmt_frame(NmtCommand::kResetNode, 1));  // someone else resets the drive
  b.step(2);
  EXPECT_EQ(b.master.faults() & cia402::kMasterFaultNmtState, cia402::kMasterFaultNmtState);
  EXPECT_FALSE(b.master.available());
}

TEST(SimDrive, SdoServerAbortsUnknownAndReadOnlyObjects) {
  DriveBench b;
  b.drive.tick(kDt);
  drain(*b.spy);
  b.spy->send(sdo_upload_request(1, 0x2000, 0));
  b.spy->send(sdo_download_request(1, 0x6061, 0, 10, 1));
  b.spy->send(sdo_download_request(1, 0x6060, 0, 10, 2));
  b.spy->send(sdo_download_request(1, 0x6060, 0, 8, 1));
  b.spy->send(sdo_upload_request(1, 0x6041, 0));
  b.spy->send(sdo_upload_request(1, 0x6060, 1));
  b.drive.tick(kDt);
  const auto out = drain(*b.spy);
  ASSERT_EQ(out.size(), 6u);
  expect_frame(out[0], 0x581, {0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06});  // no object
  expect_frame(out[1], 0x581, {0x80, 0x61, 0x60, 0x00, 0x02, 0x00, 0x01, 0x06});  // read only
  expect_frame(out[2], 0x581, {0x80, 0x60, 0x60, 0x00, 0x10, 0x00, 0x07, 0x06});  // length
  expect_frame(out[3], 0x581, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06});  // CSP: range
  expect_frame(out[4], 0x581, {0x4B, 0x41, 0x60, 0x00, 0x50, 0x02, 0x00, 0x00});  // 0x0250
  expect_frame(out[5], 0x581, {0x80, 0x60, 0x60, 0x01, 0x11, 0x00, 0x09, 0x06});  // sub-index
}

// ---- the servo core closed through the drive -------------------------------------------------------

// The servo core (10 kHz, default PID kp 45, ki 10, kd 4, Q = 1) drives the joint twice in
// lockstep: through the master and the simulated drive (encoder = the drive's position actual,
// motor = the RPDO's target torque; bridge ADC = the sim's), and directly (hal/sim devices on a
// second, identical plant). The 7.2 kg link is ramped to 0.2 rad in 1 s, with the velocity and
// the rotor's bearing friction (8 N·m s/rad, 0.1 N·m Coulomb) as feedforward, then held.
//
// Tolerances. The JTF loop (Q = 1) leaves (1 - H(0)) = 0.043 of the gravity torque
// m g l sin(0.2) = 3.51 N·m to the PID; the integrator takes it over (0.16 N·m), so the error
// is at most the P-only error 0.043 * 3.51 / (H(0) kp) = 3.5 mrad and decays with the slowest
// closed-loop pole s = -H(0) ki / (H(0) kp + (1 - H(0)) m g l cos(0.2)) = -0.22 /s: after 4 s of
// hold, 3.5 e^(-0.88) = 1.45 mrad. The drive adds the per-mille quantisation of the torque
// (50 N·m rated: 0.05 N·m steps, at most 0.025 N·m off, 0.58 mrad through H(0) kp) and two
// ticks (0.2 ms) of encoder delay, negligible against the loop's ~7 rad/s. So over the last
// second (4..5 s of hold) the link is within 1.45 + 0.58 = 2.0 mrad of 0.2 rad, and throughout
// the run the drive path stays within the quantisation's 0.6 mrad of the direct path.
struct DirectJoint {
  sim::Plant plant{sim::default_rig_config().plant};
  hal::sim::SimBridgeAdc adc{plant};
  hal::sim::SimEncoder encoder{plant};
  hal::sim::SimMotor motor{plant};
  hal::ServoHal hal{adc, encoder, motor};
  Servo servo;
};

struct DriveJoint {
  DriveBench b;
  hal::sim::SimBridgeAdc adc{b.plant};
  hal::ServoHal hal{adc, b.master, b.master};
  Servo servo;
};

TEST(ServoThroughCia402Drive, HoldsAPositionSetpointLikeTheDirectJoint) {
  const sim::RigConfig rig = sim::default_rig_config();
  DriveJoint d;
  DirectJoint j;
  ASSERT_TRUE(servo_init(d.servo, rig.servo).ok);
  ASSERT_TRUE(servo_init(j.servo, rig.servo).ok);
  d.b.master.start();

  int start_tick = -1;
  double max_diff = 0.0, max_tail_error = 0.0;
  for (int k = 0; k < 60000; ++k) {
    if (start_tick < 0 && torque_sensor_zeroed(d.servo.sensor) &&
        torque_sensor_zeroed(j.servo.sensor) && d.b.master.available()) {
      ASSERT_EQ(servo_set_mode(d.servo, Mode::kPosition), CommandResult::kOk);
      ASSERT_EQ(servo_set_mode(j.servo, Mode::kPosition), CommandResult::kOk);
      start_tick = k;
    }
    const double t = start_tick < 0 ? -1.0 : (k - start_tick) * kDt;
    if (start_tick >= 0) {
      const bool ramp = t < 1.0;
      const double w = ramp ? 0.2 : 0.0;
      const PositionSetpoint sp{static_cast<float>(0.2 * std::fmin(1.0, t)),
                                static_cast<float>(w),
                                static_cast<float>(ramp ? 8.0 * w + 0.1 : 0.0)};
      servo_set_position(d.servo, sp);
      servo_set_position(j.servo, sp);
    }
    servo_tick(d.servo, d.hal);  // servo, then the master, then the drive, then the plant
    d.b.master.tick();
    d.b.drive.tick(kDt);
    d.b.plant.advance(kDt);
    servo_tick(j.servo, j.hal);
    j.plant.advance(kDt);

    max_diff = std::fmax(max_diff, std::fabs(d.b.plant.theta_load_rad() - j.plant.theta_load_rad()));
    if (t > 5.0) max_tail_error = std::fmax(max_tail_error, std::fabs(d.b.plant.theta_load_rad() - 0.2));
  }
  ASSERT_GE(start_tick, 0);
  EXPECT_LT(start_tick, 1100);  // the auto-zero (1000 samples) is the wait, not the drive
  EXPECT_LT((60000 - start_tick) * kDt, 6.0);
  EXPECT_GT((60000 - start_tick) * kDt, 5.8);  // 1 s ramp + 4.8 s hold at least
  EXPECT_LT(max_tail_error, 2.0e-3);
  EXPECT_LT(max_diff, 0.6e-3);
  EXPECT_EQ(d.servo.faults, 0);
  EXPECT_EQ(d.b.master.faults(), 0);
  EXPECT_TRUE(d.b.master.available());
  // The drive reports the torque holding the link: m g l sin(0.2) = 3.51 N·m (70 per mille).
  EXPECT_NEAR(d.b.master.torque_actual_Nm(), 7.2 * 9.81 * 0.25 * std::sin(0.2), 0.1);
  std::printf("hold 0.2 rad: error %.3e rad at the end (direct %.3e), max |drive - direct| %.2e rad\n",
              d.b.plant.theta_load_rad() - 0.2, j.plant.theta_load_rad() - 0.2, max_diff);
}

}  // namespace
