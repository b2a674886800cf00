// jointctl scope: an HTTP server on 127.0.0.1 (cpp-httplib) that serves the page of
// tools/jointctl/scope/ and uPlot's files (installed by tools/run.sh into build/web), and
// streams the bus's telemetry to it as Server-Sent Events (GET /events, scope_stream.hpp).
// Reads the bus through BusClient::poll(). A replay waits for the first page to connect, so
// the page sees the log from its first frame; a live bus streams from the start.
// Every request passes scope_guard.hpp's checks first (Host, Origin, the run's token on a POST,
// the body's length); at most kMaxEventReaders /events streams at once.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/can.hpp"

namespace jtf::can {

class ReplayBus;

struct ScopeOptions {
  std::vector<std::uint8_t> nodes;  // empty: every node
  int port = 8765;
  std::string page_dir;   // index.html, scope.js, scope.css
  std::string uplot_dir;  // uPlot.iife.min.js, uPlot.min.css
  std::string source;     // shown on the page: "vcan0", "replay of x.log"
  // The secret a POST must carry (X-JTF-Token); empty: a fresh one (make_scope_token()). The
  // server announces http://127.0.0.1:PORT/?token=TOKEN on stderr; the page reads it there.
  std::string token;
  // Set by a caller to stop the server (tests); nullptr: SIGINT / SIGTERM.
  const std::atomic<bool>* stop = nullptr;
};

// Serves until SIGINT / SIGTERM (or *options.stop). `replay`: the bus when it is a ReplayBus (else
// nullptr). Returns the exit code: 0, or 2 when the port cannot be bound or the files are missing
// (the message on stderr).
int run_scope(const ScopeOptions& options, hal::CanBus& bus, ReplayBus* replay);

}  // namespace jtf::can
