#include "tools/jointctl/scope_guard.hpp"

#include <sys/random.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <stdexcept>

namespace jtf::can {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

// "127.0.0.1:8765", "localhost:8765", "[::1]:8765" (and without ":80" on port 80, as browsers
// send it).
bool is_local_authority(std::string_view authority, int port) {
  const std::string a = lower(authority);
  for (const char* name : {"127.0.0.1", "localhost", "[::1]"}) {
    if (a == std::string(name) + ":" + std::to_string(port)) return true;
    if (port == 80 && a == name) return true;
  }
  return false;
}

std::string shown(std::string_view value) {  // a header's value in a message, bounded
  std::string out;
  for (char c : value.substr(0, 80)) out += (c >= 0x20 && c < 0x7F) ? c : '?';
  return "'" + out + (value.size() > 80 ? "...'" : "'");
}

}  // namespace

bool scope_host_allowed(std::string_view host, int port) { return is_local_authority(host, port); }

bool scope_origin_allowed(std::string_view origin, int port) {
  constexpr std::string_view kScheme = "http://";
  return origin.substr(0, kScheme.size()) == kScheme &&
         is_local_authority(origin.substr(kScheme.size()), port);
}

std::optional<ScopeRefusal> check_scope_request(const ScopeRequest& r, int port,
                                                const std::string& token) {
  const std::string allowed = "127.0.0.1:" + std::to_string(port) +
                              ", localhost:" + std::to_string(port) +
                              " or [::1]:" + std::to_string(port);
  if (!scope_host_allowed(r.host, port))
    return ScopeRefusal{403, "Host " + shown(r.host) + " is not " + allowed +
                                 " (a page of another name, rebound to this address?)"};
  if (r.origin && !scope_origin_allowed(*r.origin, port))
    return ScopeRefusal{
        403, "Origin " + shown(*r.origin) + " is not http://127.0.0.1:" + std::to_string(port) +
                 ", http://localhost:" + std::to_string(port) + " or http://[::1]:" +
                 std::to_string(port) + ": a page of another site is not let in"};
  if (r.method == "GET" || r.method == "HEAD") return std::nullopt;
  if (r.method != "POST")
    return ScopeRefusal{405, "method " + shown(r.method) + ": only GET, HEAD and POST"};
  if (!r.origin)
    return ScopeRefusal{403, "POST without an Origin header: only the scope's own page may post"};
  if (!r.token || !same_token(*r.token, token))
    return ScopeRefusal{403, std::string("POST without the run's token in ") + kScopeTokenHeader +
                                 ": open the URL jointctl scope printed (?token=...)"};
  if (r.transfer_encoding)
    return ScopeRefusal{411, "a POST body with Transfer-Encoding " + shown(*r.transfer_encoding) +
                                 ": only a Content-Length of at most " +
                                 std::to_string(kMaxActionBodyBytes) + " bytes"};
  if (!r.content_length)
    return ScopeRefusal{411, "a POST without Content-Length: at most " +
                                 std::to_string(kMaxActionBodyBytes) + " bytes"};
  const std::string& n = *r.content_length;
  bool digits = !n.empty() && n.size() <= 9;
  for (char c : n) digits = digits && c >= '0' && c <= '9';
  if (!digits || std::stoul(n) > kMaxActionBodyBytes)
    return ScopeRefusal{413, "Content-Length " + shown(n) + ": at most " +
                                 std::to_string(kMaxActionBodyBytes) + " bytes"};
  return std::nullopt;
}

std::string make_scope_token() {
  std::array<unsigned char, 24> bytes{};
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = getrandom(bytes.data() + got, bytes.size() - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("scope: getrandom() gave no random bytes for the token");
    got += static_cast<std::size_t>(n);
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned char b : bytes) {
    out += kHex[b >> 4];
    out += kHex[b & 0xF];
  }
  return out;
}

bool same_token(std::string_view a, std::string_view b) {
  if (a.size() != b.size() || a.empty()) return false;  // the length is no secret
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace jtf::can
