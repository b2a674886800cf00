// A robot bus played from a `candump -l` log ("(1700000000.123456) vcan0 123#0011..."): receive()
// hands out the log's frames in order, stamped with their recorded time, either at the recorded
// pace (a frame becomes receivable when as much wall time has passed since the first frame as
// the log says) or all at once (as fast as the reader takes them). send() refuses every frame
// (kError): a recording cannot be commanded. jointctl scope --replay.
#pragma once
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can.hpp"

namespace jtf::can {

// The bounds of a replayed log. A 600 s log of 3 joints at 1 kHz telemetry (5.5 M frames) is
// about 230 MB: the file bound keeps it, the frame bound (32 bytes each in memory) follows.
inline constexpr std::uintmax_t kMaxReplayBytes = std::uintmax_t{256} << 20;  // 256 MiB
inline constexpr std::size_t kMaxReplayFrames = std::size_t{8} << 20;         // 8 Mi frames
inline constexpr std::size_t kMaxReplayLineBytes = 256;  // candump -l writes ~45 per frame
// The recorded span (last frame's time - first's) a paced replay would wait through.
inline constexpr double kMaxReplaySpan_s = 24.0 * 3600.0;
// candump -l's time is seconds since the epoch: below 1e10 s (the year 2286) in nanoseconds
// fits a uint64_t.
inline constexpr double kMaxReplayTime_s = 1e10;

struct ReplayLog {
  std::vector<hal::CanFrame> frames;  // timestamp_ns: recorded time, in the log's order
  std::size_t skipped_lines = 0;      // lines that do not start with '(': blank, comments, ...
};

// Reads a candump -l log. Throws jtf::InputError naming the file (and the line) for: a missing
// file, one that is not a regular file (a device, a FIFO) or larger than kMaxReplayBytes, a line
// starting with '(' that is not a frame "(seconds) iface id#data" (a time stamp that is not
// plain decimal seconds below kMaxReplayTime_s, an id that is not 3 hex digits up to 7FF or 8 up
// to 1FFFFFFF, data that is not 0 to 8 hex bytes or R), a frame earlier than the one before it,
// a span above kMaxReplaySpan_s, more than kMaxReplayFrames frames, or no frame at all.
ReplayLog read_replay_log(const std::string& path);
// The same from the text of a log (the fuzz target); `path` names it in errors.
ReplayLog parse_replay_log(std::string_view text, const std::string& path);

class ReplayBus final : public hal::CanBus {
 public:
  ReplayBus(ReplayLog log, bool as_fast_as_possible);

  hal::CanStatus send(const hal::CanFrame&) override { return hal::CanStatus::kError; }
  hal::CanStatus receive(hal::CanFrame& frame) override;

  // Starts the clock of the recorded pace (receive() starts it too, on its first call).
  void start();
  bool finished() const { return next_ == log_.frames.size(); }
  std::size_t delivered() const { return next_; }
  std::size_t size() const { return log_.frames.size(); }

 private:
  ReplayLog log_;
  bool fast_;
  bool started_ = false;
  std::chrono::steady_clock::time_point start_;
  std::size_t next_ = 0;
};

}  // namespace jtf::can
