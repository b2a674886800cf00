#include "tools/jointctl/replay_bus.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>

#include "common/input_error.hpp"

namespace jtf::can {
namespace {

std::optional<unsigned> hex_digit(char c) {
  if (c >= '0' && c <= '9') return static_cast<unsigned>(c - '0');
  if (c >= 'a' && c <= 'f') return static_cast<unsigned>(c - 'a' + 10);
  if (c >= 'A' && c <= 'F') return static_cast<unsigned>(c - 'A' + 10);
  return std::nullopt;
}

bool all_hex(std::string_view s) {
  for (char c : s)
    if (!hex_digit(c)) return false;
  return true;
}

std::uint32_t hex_value(std::string_view s) {  // s: all_hex, at most 8 digits
  std::uint32_t v = 0;
  for (char c : s) v = v * 16 + *hex_digit(c);
  return v;
}

// "(1700000000.123456)" -> nanoseconds; an error text otherwise. Plain decimal seconds only:
// no sign, exponent, nan or inf, at most 10 integer digits (below kMaxReplayTime_s) and 9
// fraction digits, so that the nanoseconds are exact and fit a uint64_t.
std::optional<std::string> parse_time(std::string_view field, std::uint64_t& ns) {
  const std::string bad = "time stamp '" + std::string(field) +
                          "' is not (seconds) in decimal, below " +
                          std::to_string(static_cast<long long>(kMaxReplayTime_s)) + " s";
  if (field.size() < 3 || field.front() != '(' || field.back() != ')') return bad;
  const std::string_view t = field.substr(1, field.size() - 2);
  const std::size_t dot = t.find('.');
  const std::string_view whole = t.substr(0, dot);
  const std::string_view fraction = dot == std::string_view::npos ? "" : t.substr(dot + 1);
  if (whole.empty() || whole.size() > 10 || fraction.size() > 9 ||
      (dot != std::string_view::npos && fraction.empty()))
    return bad;
  std::uint64_t seconds = 0, nanos = 0;
  for (char c : whole) {
    if (c < '0' || c > '9') return bad;
    seconds = seconds * 10 + static_cast<std::uint64_t>(c - '0');
  }
  std::uint64_t scale = 100'000'000;
  for (char c : fraction) {
    if (c < '0' || c > '9') return bad;
    nanos += static_cast<std::uint64_t>(c - '0') * scale;
    scale /= 10;
  }
  ns = seconds * 1'000'000'000u + nanos;  // seconds < 1e10: below 1.0e19 < 2^64
  return std::nullopt;
}

// "123#0011" / "1FFFFFFF#" / "123#R" -> the frame; an error text otherwise.
std::optional<std::string> parse_frame(std::string_view field, hal::CanFrame& frame) {
  const std::size_t hash = field.find('#');
  if (hash == std::string_view::npos) return "'" + std::string(field) + "' is not id#data";
  const std::string_view id = field.substr(0, hash), data = field.substr(hash + 1);
  if (!all_hex(id) || (id.size() != 3 && id.size() != 8))
    return "id '" + std::string(id) + "' is not 3 (standard) or 8 (extended) hex digits";
  frame.extended = id.size() == 8;
  frame.id = hex_value(id);
  if (frame.id > (frame.extended ? hal::kCanMaxExtendedId : hal::kCanMaxStandardId))
    return "id '" + std::string(id) + "' is above " + (frame.extended ? "1FFFFFFF" : "7FF");
  if (!data.empty() && data[0] == 'R') {  // a remote request, "R" or "R<dlc>"
    frame.rtr = true;
    if (data.size() > 2 || (data.size() == 2 && (data[1] < '0' || data[1] > '8')))
      return "remote request '" + std::string(data) + "' is not R or R0 .. R8";
    frame.dlc = data.size() == 2 ? static_cast<std::uint8_t>(data[1] - '0') : 0;
    return std::nullopt;
  }
  if (!all_hex(data) || data.size() % 2 != 0 || data.size() > 2 * hal::kCanMaxDlc)
    return "data '" + std::string(data) + "' is not 0 to 8 bytes in hex";
  frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < frame.dlc; ++i)
    frame.data[i] = static_cast<std::uint8_t>(hex_value(data.substr(2 * i, 2)));
  return std::nullopt;
}

// The whitespace-separated fields of a line.
std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size() && out.size() <= 3) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::string seconds_text(std::uint64_t ns) {
  return std::to_string(ns / 1'000'000'000u) + "." +
         std::to_string(ns % 1'000'000'000u + 1'000'000'000u).substr(1);
}

}  // namespace

ReplayLog parse_replay_log(std::string_view text, const std::string& path) {
  ReplayLog log;
  std::size_t line_number = 0;
  while (!text.empty()) {
    ++line_number;
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    const std::string where = "--replay: " + path + ":" + std::to_string(line_number) + ": ";
    if (line.size() > kMaxReplayLineBytes)
      throw InputError(where + "longer than " + std::to_string(kMaxReplayLineBytes) +
                       " bytes (a candump -l frame is one short line)");
    if (line.empty() || line[0] != '(') {  // not a frame: blank, a comment, ...
      ++log.skipped_lines;
      continue;
    }
    const std::vector<std::string_view> f = fields_of(line);
    if (f.size() != 3) throw InputError(where + "not a candump -l frame \"(time) iface id#data\"");
    hal::CanFrame frame;
    if (auto why = parse_time(f[0], frame.timestamp_ns)) throw InputError(where + *why);
    if (auto why = parse_frame(f[2], frame)) throw InputError(where + *why);
    if (!log.frames.empty()) {
      // In order and within the span: a paced replay waits for each frame's recorded time
      // after the first (an earlier one, or one far later, would stall it).
      const std::uint64_t previous = log.frames.back().timestamp_ns;
      const std::uint64_t first = log.frames.front().timestamp_ns;
      if (frame.timestamp_ns < previous)
        throw InputError(where + "time " + seconds_text(frame.timestamp_ns) +
                         " s is before the previous frame's " + seconds_text(previous) + " s");
      if (frame.timestamp_ns - first > static_cast<std::uint64_t>(kMaxReplaySpan_s * 1e9))
        throw InputError(where + "time " + seconds_text(frame.timestamp_ns) + " s is more than " +
                         std::to_string(static_cast<long>(kMaxReplaySpan_s)) +
                         " s after the first frame's " + seconds_text(first) + " s");
    }
    if (log.frames.size() == kMaxReplayFrames)
      throw InputError(where + "more than " + std::to_string(kMaxReplayFrames) + " frames");
    log.frames.push_back(frame);
  }
  if (log.frames.empty())
    throw InputError("--replay: '" + path +
                     "' holds no candump -l frame (\"(time) iface id#data\")");
  return log;
}

ReplayLog read_replay_log(const std::string& path) {
  // A regular file of bounded size only: /dev/zero or /dev/urandom would be read forever, a
  // FIFO would block, a huge file would fill the memory. O_NONBLOCK: opening a FIFO does not
  // wait for a writer; fstat on the open file: what is read is what was checked.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError("--replay: cannot read '" + path + "'");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError("--replay: cannot read '" + path + "'");
  if (!S_ISREG(st.st_mode)) throw InputError("--replay: '" + path + "' is not a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxReplayBytes)
    throw InputError("--replay: '" + path + "' is larger than " + std::to_string(kMaxReplayBytes) +
                     " bytes");
  // Read at most one byte more than the bound: a file that grows while read is refused too.
  std::string text(static_cast<std::size_t>(st.st_size) + 1, '\0');
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      if (text.size() > kMaxReplayBytes)
        throw InputError("--replay: '" + path + "' is larger than " +
                         std::to_string(kMaxReplayBytes) + " bytes");
      text.resize(std::min<std::size_t>(2 * text.size() + 4096, kMaxReplayBytes + 1));
    }
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError("--replay: cannot read '" + path + "': " + std::strerror(errno));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return parse_replay_log(text, path);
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
