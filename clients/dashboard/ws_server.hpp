#pragma once
// The dashboard bridge's browser side: one libwebsockets event loop serving the page's static
// files over HTTP and the Hub's messages over WebSocket (subprotocol "myofem-dashboard.v1").
//
// Access (admission.hpp): a connection is admitted when its Origin (if the browser sent one) names
// the host it connected to, so a page of another site cannot read the muscles; then, when a token
// is set, when its URL carries ?token=<token>, and without one, when its Host is a loopback address
// (against DNS rebinding). Off loopback a token is required (see needs_token).

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "clients/dashboard/admission.hpp"
#include "clients/dashboard/hub.hpp"

struct lws;
struct lws_context;

namespace myofem::dashboard {

struct WsServerOptions {
  std::string bind = "127.0.0.1";  // an IPv4/IPv6 address, or "0.0.0.0" for every interface
  int port = 8080;
  std::string token;      // empty: none asked for
  std::string web_root;   // index.html, dashboard.js, style.css
  std::string three_dir;  // node_modules/three (build/, examples/jsm/)
  std::string uplot_dir;  // node_modules/uplot/dist
};

class WsServer {
 public:
  /// Listens. @throws std::runtime_error naming the address when it cannot (in use, invalid).
  WsServer(const WsServerOptions& options, Hub& hub);
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  /// Serves until `stop` is set (then notify()).
  void run(const std::atomic<bool>& stop);
  /// Thread-safe: the hub has news; every connection is offered what it lacks.
  void notify();

  int port() const { return port_; }
  int connections() const { return connections_.load(); }

  struct Impl;  // the libwebsockets callback's view

 private:
  std::unique_ptr<Impl> impl_;
  lws_context* context_ = nullptr;
  int port_ = 0;
  std::atomic<int> connections_{0};
};

}  // namespace myofem::dashboard
