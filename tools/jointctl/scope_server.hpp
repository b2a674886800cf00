// jointctl scope: an HTTP server on 127.0.0.1 (cpp-httplib) that serves the page of
// tools/jointctl/scope/ and uPlot's files (installed by tools/run.sh into build/web), and
// streams the bus's telemetry to it as Server-Sent Events (GET /events, scope_stream.hpp).
// Reads the bus through BusClient::poll(). A replay waits for the first page to connect, so
// the page sees the log from its first frame; a live bus streams from the start.
#pragma once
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
};

// Serves until SIGINT / SIGTERM. `replay`: the bus when it is a ReplayBus (else nullptr).
// Returns the exit code: 0, or 2 when the port cannot be bound or the files are missing (the
// message on stderr).
int run_scope(const ScopeOptions& options, hal::CanBus& bus, ReplayBus* replay);

}  // namespace jtf::can
