// A robot bus played from a `candump -l` log ("(1700000000.123456) vcan0 123#0011..."): receive()
// hands out the log's frames in order, stamped with their recorded time, either at the recorded
// pace (a frame becomes receivable when as much wall time has passed since the first frame as
// the log says) or all at once (as fast as the reader takes them). send() refuses every frame
// (kError): a recording cannot be commanded. jointctl scope --replay.
#pragma once
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "hal/can.hpp"

namespace jtf::can {

struct ReplayLog {
  std::vector<hal::CanFrame> frames;  // timestamp_ns: recorded time
  std::size_t skipped_lines = 0;      // blank, comments, or not a frame
};

// Reads a candump -l log; jtf::InputError naming the file when it cannot be read or holds no
// timestamped frame.
ReplayLog read_replay_log(const std::string& path);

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
