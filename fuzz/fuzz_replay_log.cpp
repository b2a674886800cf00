// libFuzzer target: the candump -l reader of `jointctl scope --replay`
// (tools/jointctl/replay_bus.hpp). The input is a log's text. Invariants: frames or an
// InputError naming the problem, never another exception, a crash, a hang or a sanitizer report;
// every frame kept fits its format (id, dlc), the time stamps are in order and within the span a
// paced replay waits through, and a fast replay hands out each frame once.
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "common/input_error.hpp"
#include "tools/jointctl/replay_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jtf::can;
  ReplayLog log;
  try {
    log = parse_replay_log(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const jtf::InputError&) {
    return 0;
  } catch (const std::exception&) {
    std::abort();
  }
  if (log.frames.empty()) std::abort();
  const std::uint64_t first = log.frames.front().timestamp_ns;
  std::uint64_t previous = first;
  for (const jtf::hal::CanFrame& f : log.frames) {
    if (!jtf::hal::frame_is_valid(f)) std::abort();
    if (f.timestamp_ns < previous) std::abort();
    if (static_cast<double>(f.timestamp_ns - first) > kMaxReplaySpan_s * 1e9) std::abort();
    previous = f.timestamp_ns;
  }
  const std::size_t frames = log.frames.size();
  ReplayBus bus(std::move(log), true);
  jtf::hal::CanFrame f;
  std::size_t got = 0;
  while (bus.receive(f) == jtf::hal::CanStatus::kOk) ++got;
  if (got != frames || !bus.finished()) std::abort();
  return 0;
}
