#include "clients/dashboard/ws_server.hpp"

#include <libwebsockets.h>

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace myofem::dashboard {
namespace {

constexpr const char* kSubprotocol = "myofem-dashboard.v1";

// Kernel send buffer per WebSocket (bytes; Linux doubles it). What a browser has not read
// waits there, so it bounds how stale the "newest" message can be: 256 KiB is ~40 mesh frames
// of the paper's surface, and ample for 400 kB/s at 100 ms of round trip.
constexpr int kSendBufferBytes = 256 * 1024;

struct Connection {
  Hub::Cursor cursor;
  Message msg;
  std::vector<unsigned char> buf;  // LWS_PRE bytes of headroom, then the payload
};

struct SessionData {
  Connection* c;
};

std::string header(lws* wsi, lws_token_indexes h) {
  const int n = lws_hdr_total_length(wsi, h);
  if (n <= 0) return {};
  std::string s(static_cast<size_t>(n) + 1, '\0');
  if (lws_hdr_copy(wsi, s.data(), n + 1, h) < 0) return {};
  s.resize(static_cast<size_t>(n));
  return s;
}

// Binds a socket to the address once, so a wrong address or a port in use is an error now:
// libwebsockets would log it and retry every 30 s, waiting for the interface to appear.
void check_bindable(const std::string& bind, int port, bool any) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string where = bind + ":" + std::to_string(port);
  const std::string service = std::to_string(port);
  if (const int rc = getaddrinfo(any ? nullptr : bind.c_str(), service.c_str(), &hints, &found))
    throw std::runtime_error("cannot listen on " + where + ": " + gai_strerror(rc));
  int err = 0;
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
    if (fd < 0) continue;
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    err = ::bind(fd, a->ai_addr, a->ai_addrlen) == 0 ? 0 : errno;
    close(fd);
    if (err == 0) break;
  }
  freeaddrinfo(found);
  if (err != 0) throw std::runtime_error("cannot listen on " + where + ": " + std::strerror(err));
}

}  // namespace

struct WsServer::Impl {
  Impl(Hub& h, std::string t, std::atomic<int>* n) : hub(h), token(std::move(t)), connections(n) {}
  Hub& hub;
  std::string token;
  std::atomic<int>* connections;
  // libwebsockets keeps pointers into these: they live as long as the context.
  std::string three_dir, uplot_dir, web_root;
  lws_http_mount mounts[3]{};
  lws_protocols protocols[2]{};
  lws_protocol_vhost_options mime_mjs{};

  // Whether this upgrade request may become a connection (see the header's "Access").
  bool admit(lws* wsi) const {
    char buf[256];
    const UpgradeRequest r{header(wsi, WSI_TOKEN_ORIGIN), header(wsi, WSI_TOKEN_HOST),
                           lws_get_urlarg_by_name(wsi, "token=", buf, sizeof buf)};
    const std::string why = admission_refusal(r, token);
    if (!why.empty()) lwsl_warn("myofem-dashboard: refused a WebSocket: %s\n", why.c_str());
    return why.empty();
  }

  // Sends the next message the connection lacks; asks to be called again while there is one.
  int write_next(lws* wsi, Connection& c) {
    if (!hub.next(c.cursor, c.msg)) return 0;
    const size_t n = c.msg.binary ? c.msg.bytes.size() : c.msg.text.size();
    c.buf.resize(LWS_PRE + n);
    std::memcpy(
        c.buf.data() + LWS_PRE,
        c.msg.binary ? c.msg.bytes.data() : reinterpret_cast<const uint8_t*>(c.msg.text.data()), n);
    const int w =
        lws_write(wsi, c.buf.data() + LWS_PRE, n, c.msg.binary ? LWS_WRITE_BINARY : LWS_WRITE_TEXT);
    if (w < static_cast<int>(n)) return -1;  // the connection is gone: close it
    // lws calls back once the socket drained this one, so a slow browser is offered less often
    // and each time the newest (the Hub's cursor), never a queue.
    lws_callback_on_writable(wsi);
    return 0;
  }
};

namespace {

int callback(lws* wsi, lws_callback_reasons reason, void* user, void* in, size_t len) {
  lws_context* ctx = lws_get_context(wsi);
  auto* impl = static_cast<WsServer::Impl*>(lws_context_user(ctx));
  auto* session = static_cast<SessionData*>(user);
  switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION:
      return impl->admit(wsi) ? 0 : 1;
    case LWS_CALLBACK_ESTABLISHED: {
      const int fd = lws_get_socket_fd(wsi);
      if (fd >= 0)
        setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &kSendBufferBytes, sizeof kSendBufferBytes);
      session->c = new Connection;
      impl->connections->fetch_add(1);
      lws_callback_on_writable(wsi);
      return 0;
    }
    case LWS_CALLBACK_SERVER_WRITEABLE:
      return session->c ? impl->write_next(wsi, *session->c) : 0;
    case LWS_CALLBACK_RECEIVE:
      return 0;  // the page sends nothing the bridge needs
    case LWS_CALLBACK_CLOSED:
      if (session->c) {
        // What this browser was too slow to take: the figure to look at when a page lags.
        const Hub::Cursor& c = session->c->cursor;
        if (c.mesh_frames_skipped || c.states_skipped)
          std::fprintf(stderr,
                       "myofem-dashboard: a browser left; %llu mesh frames and %llu states were "
                       "newer than it could take and skipped\n",
                       static_cast<unsigned long long>(c.mesh_frames_skipped),
                       static_cast<unsigned long long>(c.states_skipped));
        delete session->c;
        session->c = nullptr;
        impl->connections->fetch_sub(1);
      }
      return 0;
    case LWS_CALLBACK_EVENT_WAIT_CANCELLED:
      lws_callback_on_writable_all_protocol(ctx, &impl->protocols[0]);
      return 0;
    default:
      break;
  }
  return lws_callback_http_dummy(wsi, reason, user, in, len);
}

lws_http_mount file_mount(const char* mountpoint, const std::string& dir,
                          const lws_http_mount* next, const char* def) {
  lws_http_mount m;
  std::memset(&m, 0, sizeof m);
  m.mount_next = next;
  m.mountpoint = mountpoint;
  m.origin = dir.c_str();
  m.def = def;
  m.origin_protocol = LWSMPRO_FILE;
  m.mountpoint_len = static_cast<unsigned char>(std::strlen(mountpoint));
  m.cache_max_age = 0;
  m.cache_revalidate = 1;
  return m;
}

}  // namespace

WsServer::WsServer(const WsServerOptions& o, Hub& hub)
    : impl_(new Impl(hub, o.token, &connections_)) {
  Impl& im = *impl_;
  im.three_dir = o.three_dir;
  im.uplot_dir = o.uplot_dir;
  im.web_root = o.web_root;
  std::memset(&im.mime_mjs, 0, sizeof im.mime_mjs);
  im.mime_mjs.name = ".mjs";
  im.mime_mjs.value = "text/javascript";
  im.mounts[2] = file_mount("/", im.web_root, nullptr, "index.html");
  im.mounts[1] = file_mount("/vendor/uplot", im.uplot_dir, &im.mounts[2], nullptr);
  im.mounts[0] = file_mount("/vendor/three", im.three_dir, &im.mounts[1], nullptr);
  for (auto& m : im.mounts) m.extra_mimetypes = &im.mime_mjs;
  std::memset(im.protocols, 0, sizeof im.protocols);
  im.protocols[0].name = kSubprotocol;
  im.protocols[0].callback = callback;
  im.protocols[0].per_session_data_size = sizeof(SessionData);
  im.protocols[0].rx_buffer_size = 4096;

  lws_set_log_level(LLL_ERR | LLL_WARN, nullptr);
  lws_context_creation_info info;
  std::memset(&info, 0, sizeof info);
  info.port = o.port;
  const bool any = o.bind == "0.0.0.0" || o.bind == "::" || o.bind == "*";
  if (o.port != 0) check_bindable(o.bind, o.port, any);
  info.iface = any ? nullptr : o.bind.c_str();
  if (o.bind.find(':') == std::string::npos && !any) info.options |= LWS_SERVER_OPTION_DISABLE_IPV6;
  info.protocols = im.protocols;
  info.mounts = &im.mounts[0];
  info.user = &im;
  info.options |= LWS_SERVER_OPTION_VALIDATE_UTF8;
  context_ = lws_create_context(&info);
  const std::string where = o.bind + ":" + std::to_string(o.port);
  if (context_ == nullptr)
    throw std::runtime_error("cannot listen on " + where + " (address in use, or not this host's)");
  lws_vhost* vh = lws_get_vhost_by_name(context_, "default");
  port_ = vh ? lws_get_vhost_listen_port(vh) : o.port;
  if (port_ <= 0) {
    lws_context_destroy(context_);
    throw std::runtime_error("cannot listen on " + where);
  }
}

WsServer::~WsServer() {
  if (context_) lws_context_destroy(context_);
}

void WsServer::run(const std::atomic<bool>& stop) {
  while (!stop.load())
    if (lws_service(context_, 0) < 0) break;
}

void WsServer::notify() { lws_cancel_service(context_); }

}  // namespace myofem::dashboard
