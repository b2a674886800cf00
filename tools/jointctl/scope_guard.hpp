// What jointctl scope's HTTP server lets in, checked on every request before any handler runs
// (the model: Jupyter's and the browser-debugging protocols' answers to web pages and DNS
// rebinding). The server listens on 127.0.0.1 only, but any page the user opens in a browser can
// send it requests: a cross-site form post needs no preflight, and a page whose name is rebound
// to 127.0.0.1 reads the answers. So:
//   - the Host header must be 127.0.0.1:PORT, localhost:PORT or [::1]:PORT (a rebound page sends
//     its own name);
//   - an Origin header, when there is one, must be one of those origins (http://...);
//   - a POST (the only state-changing request: /action) must carry that Origin and the run's
//     secret token in the X-JTF-Token header (a form cannot set a header; a page of another
//     origin cannot read the token);
//   - a POST's body must have a Content-Length of at most kMaxActionBodyBytes (a chunked body or
//     one without a length would be read to its end, however long);
//   - only GET, HEAD and POST (httplib reads the body of a PUT, PATCH or DELETE whatever the
//     route).
// Everything else: 403 (411, 413 or 405 for the body and method), with a one-line reason.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace jtf::can {

// An action is a few short fields ("node=1&command=set&name=...&value=..."): 4 KiB is plenty.
inline constexpr std::size_t kMaxActionBodyBytes = 4096;
// /events streams at once; each holds one of the server's threads while it is open.
inline constexpr int kMaxEventReaders = 4;
// The server's threads: the event readers, a browser's 6 connections per host, and more.
inline constexpr int kScopeHttpThreads = 16;
inline constexpr const char* kScopeTokenHeader = "X-JTF-Token";

// The parts of a request the checks look at (empty: the header is absent).
struct ScopeRequest {
  std::string method;
  std::string path;
  std::string host;
  std::optional<std::string> origin;
  std::optional<std::string> token;  // X-JTF-Token
  std::optional<std::string> content_length;
  std::optional<std::string> transfer_encoding;
};

struct ScopeRefusal {
  int status = 403;
  std::string message;  // the reason, one line
};

// nullopt: let the request through; else the refusal to answer with (nothing else runs).
std::optional<ScopeRefusal> check_scope_request(const ScopeRequest& request, int port,
                                                const std::string& token);

// True for the allowed Host values and origins of `port`.
bool scope_host_allowed(std::string_view host, int port);
bool scope_origin_allowed(std::string_view origin, int port);

// A fresh secret: 24 bytes (192 bits) from getrandom(), as 48 hex digits. Throws
// std::runtime_error when the kernel gives none.
std::string make_scope_token();
// a == b in a time that does not depend on where they differ.
bool same_token(std::string_view a, std::string_view b);

}  // namespace jtf::can
