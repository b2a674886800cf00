// jointctl scope's pieces without a browser: the replay bus (tools/jointctl/replay_bus.hpp) and
// the stream of events (tools/jointctl/scope_stream.hpp). The page itself: browser_scope.py.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "common/input_error.hpp"
#include "firmware/can/protocol.hpp"
#include "firmware/faults.hpp"
#include "tools/can/bus_client.hpp"
#include "tools/jointctl/replay_bus.hpp"
#include "tools/jointctl/scope_stream.hpp"

namespace {

using namespace jtf;
using namespace jtf::can;

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

hal::CanFrame frame(Function f, std::uint8_t node, std::initializer_list<float> fields,
                    std::uint64_t t_ns) {
  const FrameSpec& spec = frame_spec(f);
  hal::CanFrame out{
      can_id(f, node), false, false, static_cast<std::uint8_t>(spec.length), {}, t_ns};
  int i = 0;
  for (float v : fields) encode_field(spec.fields[i++], v, out.data);
  return out;
}

// One telemetry set of `node` at t_ns: MOTION, TORQUE, STATE.
void telemetry(ScopeStream& s, std::uint8_t node, std::uint64_t t_ns, float theta, Mode mode,
               std::uint8_t flags, std::uint16_t fault_bits) {
  s.add(decode_message(frame(Function::kTelemetryMotion, node, {theta, 2.0f * theta}, t_ns)));
  s.add(decode_message(frame(Function::kTelemetryTorque, node, {0.5f, -0.25f}, t_ns)));
  s.add(decode_message(frame(
      Function::kTelemetryState, node,
      {0.1f, static_cast<float>(mode), static_cast<float>(flags), static_cast<float>(fault_bits)},
      t_ns)));
}

std::string joined(const std::vector<std::string>& events) {
  std::string out;
  for (const std::string& e : events) out += e;
  return out;
}

TEST(ReplayBus, ReadsCandumpLogFramesWithTheirTimes) {
  const std::string path = write_file("scope_a.log",
                                      "(100.000000) vcan0 441#0000803F00000000\n"
                                      "garbage line\n"
                                      "(100.050000) vcan0 081#\n");
  ReplayLog log = read_replay_log(path);
  ASSERT_EQ(log.frames.size(), 2u);
  EXPECT_EQ(log.skipped_lines, 1u);
  EXPECT_EQ(log.frames[0].id, 0x441u);
  EXPECT_EQ(log.frames[0].dlc, 8);
  EXPECT_EQ(log.frames[0].data[2], 0x80);
  EXPECT_EQ(log.frames[0].timestamp_ns, 100'000'000'000u);
  EXPECT_EQ(log.frames[1].timestamp_ns, 100'050'000'000u);
}

TEST(ReplayBus, RejectsAFileWithoutFramesNamingTheOption) {
  const std::string path = write_file("scope_b.log", "  vcan0  123   [1]  01\n");  // no time
  try {
    read_replay_log(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--replay"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_replay_log(::testing::TempDir() + "no_such_file.log"), InputError);
}

TEST(ReplayBus, KeepsTheRecordedPaceOrGoesAsFastAsPossible) {
  const std::string path = write_file("scope_c.log",
                                      "(5.000000) vcan0 081#\n"
                                      "(5.080000) vcan0 081#\n");
  ReplayBus fast(read_replay_log(path), true);
  hal::CanFrame f;
  EXPECT_EQ(fast.receive(f), hal::CanStatus::kOk);
  EXPECT_EQ(fast.receive(f), hal::CanStatus::kOk);
  EXPECT_EQ(fast.receive(f), hal::CanStatus::kEmpty);
  EXPECT_TRUE(fast.finished());
  EXPECT_EQ(fast.send(f), hal::CanStatus::kError);  // a recording takes no command

  ReplayBus paced(read_replay_log(path), false);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(paced.receive(f), hal::CanStatus::kOk);  // the first frame at once
  while (paced.receive(f) != hal::CanStatus::kOk)
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  // The second frame 80 ms (recorded) after the first, not before.
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(80));
}

TEST(ScopeStream, BatchesEachNodesRecordsWithTheSetpointInForce) {
  ScopeStream s({1});
  telemetry(s, 1, 1'000'000'000, 0.25f, Mode::kPosition, 1, 0);
  s.add(decode_message(frame(Function::kPositionSetpoint, 1, {0.5f, 0.0f, 0.0f}, 1'005'000'000)));
  telemetry(s, 1, 1'010'000'000, 0.5f, Mode::kPosition, 1, 0);
  telemetry(s, 2, 1'010'000'000, 9.0f, Mode::kPosition, 1, 0);  // not a wanted node
  const std::string events = joined(s.take());
  EXPECT_NE(events.find("event: telemetry\ndata: {\"node\":1,\"t\":[0,0.01],\"theta\":[0.25,0.5],"
                        "\"omega\":[0.5,1],\"tau_J\":[0.5,0.5],\"tau_Md\":[-0.25,-0.25],"
                        "\"theta_d\":[null,0.5],\"tau_u\":[null,null]}\n\n"),
            std::string::npos)
      << events;
  EXPECT_EQ(events.find("\"node\":2"), std::string::npos) << events;
  EXPECT_EQ(s.frames_in(), 10u);  // counted, also the unwanted node's
  EXPECT_EQ(s.stats_json(), "{\"frames_in\":10,\"records\":{\"1\":2}}");
  EXPECT_EQ(joined(s.take()), "");  // taken once
}

TEST(ScopeStream, TellsModeAndFaultChangesByName) {
  ScopeStream s({});
  telemetry(s, 3, 0, 0.0f, Mode::kDisabled, 0, 0);
  telemetry(s, 3, 10'000'000, 0.0f, Mode::kDisabled, 0, 0);  // no change: no event
  telemetry(s, 3, 20'000'000, 0.0f, Mode::kTorque, 3, 0);
  const std::uint16_t faults = bit(Fault::kOverload) | bit(Fault::kWatchdog);
  telemetry(s, 3, 30'000'000, 0.0f, Mode::kDisabled, 2, faults);
  const std::string events = joined(s.take());
  const auto status = [](const std::string& data) {
    return "event: status\ndata: " + data + "\n\n";
  };
  const std::string want =
      status(
          "{\"node\":3,\"t\":0,\"mode\":\"disabled\",\"enabled\":false,\"jtf\":false,\"faults\":[]"
          "}") +
      status(
          "{\"node\":3,\"t\":0.02,\"mode\":\"torque\",\"enabled\":true,\"jtf\":true,\"faults\":[]"
          "}") +
      status(
          "{\"node\":3,\"t\":0.03,\"mode\":\"disabled\",\"enabled\":false,\"jtf\":true,"
          "\"faults\":[\"overload\",\"watchdog\"]}");
  EXPECT_EQ(events.substr(0, want.size()), want);
  // A page that connects now gets the last one.
  EXPECT_EQ(s.status_snapshot(),
            status("{\"node\":3,\"t\":0.03,\"mode\":\"disabled\",\"enabled\":"
                   "false,\"jtf\":true,\"faults\":[\"overload\",\"watchdog\"]}"));
}

// A node in the compact telemetry format (TELEMETRY_COMPACT: no state) is plotted from its
// compact frames and its status comes from its heartbeat: no "disabled" made up from a frame
// that does not carry the mode.
TEST(ScopeStream, ACompactNodesStatusComesFromItsHeartbeat) {
  ScopeStream s({});
  s.add(decode_message(frame(Function::kHeartbeat, 2,
                             {static_cast<float>(Mode::kTorque), 1.0f, 0.0f, 0.0f, 7.0f}, 0)));
  for (int k = 0; k < 3; ++k)
    s.add(decode_message(
        frame(Function::kTelemetryCompact, 2, {0.25f * k, 1.0f, 0.3f}, 1'000'000ull * k)));
  const std::string events = joined(s.take());
  EXPECT_NE(events.find("\"node\":2,\"t\":0,\"mode\":\"torque\",\"enabled\":true"),
            std::string::npos)
      << events;
  EXPECT_EQ(events.find("\"mode\":\"disabled\""), std::string::npos) << events;
  EXPECT_NE(s.stats_json().find("\"2\":3"), std::string::npos) << s.stats_json();  // 3 records
}

TEST(ScopeHub, EveryReaderGetsEveryEventAndALaggardIsToldWhatItLost) {
  ScopeHub hub;
  std::uint64_t a = hub.oldest(), b = hub.oldest();
  hub.publish({"x", "y"});
  EXPECT_EQ(hub.wait(a, std::chrono::milliseconds(0)), "xy");
  hub.publish({"z"});
  EXPECT_EQ(hub.wait(a, std::chrono::milliseconds(0)), "z");
  EXPECT_EQ(hub.wait(b, std::chrono::milliseconds(0)), "xyz");
  EXPECT_EQ(hub.wait(a, std::chrono::milliseconds(10)), "");  // nothing new: timeout

  std::uint64_t late = hub.end();
  const std::string big(ScopeHub::kMaxBytes / 4, 'e');
  for (int i = 0; i < 5; ++i) hub.publish({big});  // the first no longer fits
  const std::string got = hub.wait(late, std::chrono::milliseconds(0));
  EXPECT_EQ(got.rfind("event: lost\ndata: {\"events\":", 0), 0u) << got.substr(0, 40);
  // 5 x kMaxBytes / 4 is over the bound: x, y, z and the first big one go; `late` had read x, y, z.
  EXPECT_EQ(hub.lost(), 1u);
  hub.close();
  EXPECT_TRUE(hub.closed());
}

}  // namespace
