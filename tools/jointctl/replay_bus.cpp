#include "tools/jointctl/replay_bus.hpp"

#include <cmath>
#include <fstream>

#include "common/input_error.hpp"
#include "tools/can/can_text.hpp"

namespace jtf::can {

ReplayLog read_replay_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--replay: cannot read '" + path + "'");
  ReplayLog log;
  std::string line;
  while (std::getline(in, line)) {
    hal::CanFrame frame;
    // candump -l: "(seconds.micros) iface id#data"; the time is what the pace needs.
    const auto open = line.find('('), close = line.find(')');
    double t_s = 0.0;
    if (open != 0 || close == std::string::npos || !parse_candump_line(line, frame)) {
      ++log.skipped_lines;
      continue;
    }
    try {
      t_s = std::stod(line.substr(1, close - 1));
    } catch (const std::exception&) {
      ++log.skipped_lines;
      continue;
    }
    if (!std::isfinite(t_s) || t_s < 0.0) {
      ++log.skipped_lines;
      continue;
    }
    frame.timestamp_ns = static_cast<std::uint64_t>(std::llround(t_s * 1e9));
    log.frames.push_back(frame);
  }
  if (log.frames.empty())
    throw InputError("--replay: '" + path +
                     "' holds no candump -l frame (\"(time) iface id#data\")");
  return log;
}

ReplayBus::ReplayBus(ReplayLog log, bool as_fast_as_possible)
    : log_(std::move(log)), fast_(as_fast_as_possible) {}

void ReplayBus::start() {
  if (started_) return;
  started_ = true;
  start_ = std::chrono::steady_clock::now();
}

hal::CanStatus ReplayBus::receive(hal::CanFrame& frame) {
  start();
  if (finished()) return hal::CanStatus::kEmpty;
  const hal::CanFrame& next = log_.frames[next_];
  if (!fast_) {
    const auto recorded = std::chrono::nanoseconds(next.timestamp_ns - log_.frames[0].timestamp_ns);
    if (std::chrono::steady_clock::now() - start_ < recorded) return hal::CanStatus::kEmpty;
  }
  frame = next;
  ++next_;
  return hal::CanStatus::kOk;
}

}  // namespace jtf::can
