#pragma once
// Who may open the dashboard's WebSocket: the rule ws_server.hpp's "Access" describes, as a
// pure function of the upgrade request's headers, so that every case has a test and the
// handling of hostile headers and tokens can be fuzzed without a socket.

#include <string>

namespace myofem::dashboard {

/// True unless `bind` is a loopback address (127.0.0.0/8, ::1, "localhost").
bool needs_token(const std::string& bind);
/// Whether an HTTP Host header ("127.0.0.1:8080", "[::1]:8080", "localhost") names a loopback
/// address: without a token, only those are admitted.
bool host_is_loopback(const std::string& host_header);

/// The parts of a WebSocket upgrade request admission looks at, as received.
struct UpgradeRequest {
  std::string origin;           ///< Origin header ("" when the client sent none)
  std::string host;             ///< Host header
  const char* token = nullptr;  ///< the URL's ?token= value, null when absent
};

/// "" when `r` is admitted by a server whose token is `token` ("" for none), else why not (for
/// the log): an Origin (case-insensitive, scheme stripped) that is not the Host; without a
/// token, a Host that is not loopback; with one, a missing or different ?token= (compared in
/// constant time).
std::string admission_refusal(const UpgradeRequest& r, const std::string& token);

}  // namespace myofem::dashboard
