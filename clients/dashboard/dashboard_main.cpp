// myofem-dashboard: the biofeedback dashboard's bridge. Subscribes to every muscle on the DDS
// domain (state, surface mesh, topology, status), serves the page (web/) and streams to it
// over WebSocket: mesh positions as binary messages, everything else as small JSON ones.
// Prints the page's address; binds 127.0.0.1 unless told otherwise, and then needs a token.

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "clients/common/client_options.hpp"
#include "clients/dashboard/dds_feed.hpp"
#include "clients/dashboard/hub.hpp"
#include "clients/dashboard/ws_server.hpp"
#include "common/build_info.hpp"
#include "common/installed_paths.hpp"

namespace myofem::dashboard {
namespace {

namespace fs = std::filesystem;

// 128 random bits as hex, for --token auto.
std::string random_token() {
  std::ifstream urandom("/dev/urandom", std::ios::binary);
  unsigned char b[16] = {};
  if (!urandom.read(reinterpret_cast<char*>(b), sizeof b))
    throw std::runtime_error("cannot read /dev/urandom for --token auto");
  std::string s;
  char hex[3];
  for (unsigned char c : b) {
    std::snprintf(hex, sizeof hex, "%02x", c);
    s += hex;
  }
  return s;
}

void require_file(const fs::path& p, const std::string& what) {
  if (!fs::is_regular_file(p)) throw std::runtime_error("missing " + p.string() + ": " + what);
}

int run(const msgs::DomainSettings& domain, WsServerOptions o, bool open_browser) {
  if (o.token == "auto") o.token = random_token();
  // URL-safe characters only: the token goes into the page's address as it is.
  for (const char ch : o.token)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.' ||
          ch == '~'))
      throw std::runtime_error(std::string("--token: '") + ch +
                               "' is not accepted; use letters, digits and - _ . ~");
  if (needs_token(o.bind) && o.token.size() < 16)
    throw std::runtime_error("--bind " + o.bind +
                             " is not a loopback address: give --token (16 characters or "
                             "more) for the page to present, or --token auto");
  if (o.three_dir.empty()) o.three_dir = (fs::path(o.web_root) / "node_modules/three").string();
  if (o.uplot_dir.empty())
    o.uplot_dir = (fs::path(o.web_root) / "node_modules/uplot/dist").string();
  require_file(fs::path(o.web_root) / "index.html",
               "--web-root is the page's folder, clients/dashboard/web");
  const std::string install = "the page's packages are not installed; run `npm ci --prefix " +
                              o.web_root + "` (./scripts/demo does)";
  require_file(fs::path(o.three_dir) / "build/three.module.js", install);
  require_file(fs::path(o.uplot_dir) / "uPlot.esm.js", install);

  // Signals go to the main thread's sigwait only (blocked before any thread exists).
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  Hub hub;
  WsServer server(o, hub);
  DdsFeed feed(domain, hub, [&server] { server.notify(); });
  std::atomic<bool> stop{false};

  std::string host = o.bind;
  if (host == "0.0.0.0" || host == "::" || host == "*") {
    char name[256] = "localhost";
    gethostname(name, sizeof name - 1);
    host = name;
  } else if (host.find(':') != std::string::npos) {
    host = "[" + host + "]";
  }
  const std::string url = "http://" + host + ":" + std::to_string(server.port()) + "/" +
                          (o.token.empty() ? "" : "?token=" + o.token);
  std::printf("myofem-dashboard: open %s (DDS domain %u)\n", url.c_str(), domain.domain_id);
  std::fflush(stdout);

  std::thread dds([&] { feed.run(stop); });
  std::thread ws([&] { server.run(stop); });
  if (open_browser && std::getenv("DISPLAY") != nullptr) {
    const std::string cmd = "xdg-open '" + url + "' >/dev/null 2>&1 &";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "myofem-dashboard: xdg-open failed\n");
  }
  int sig = 0;
  sigwait(&stop_signals, &sig);
  stop = true;
  feed.wake();
  server.notify();
  dds.join();
  ws.join();
  if (feed.dropped())
    std::fprintf(stderr, "myofem-dashboard: %llu inconsistent DDS samples dropped\n",
                 static_cast<unsigned long long>(feed.dropped()));
  return 0;
}

}  // namespace
}  // namespace myofem::dashboard

int main(int argc, char** argv) {
  myofem::msgs::DomainSettings domain;
  myofem::dashboard::WsServerOptions o;
  // The checkout's page, else the package's.
  o.web_root = myofem::checkout_else_installed(MYOFEM_DASHBOARD_WEB, "clients/dashboard/web");
  bool open_browser = false;
  CLI::App app{
      "myofem-dashboard: the biofeedback dashboard (a web page) for every muscle on "
      "the DDS domain"};
  app.set_version_flag("--version", myofem::version_text("myofem-dashboard"));
  app.add_option("--bind", o.bind, "Address to listen on; off loopback, a --token is required")
      ->capture_default_str();
  app.add_option("--port", o.port, "TCP port (0: any free one, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--token", o.token,
                 "Secret the page must present (?token=...); 'auto' makes a random one");
  app.add_option("--web-root", o.web_root, "The page's files (with node_modules/ installed)")
      ->capture_default_str();
  app.add_flag("--open", open_browser, "Open the page with xdg-open when a display is set");
  myofem::clients::add_domain_options(app, &domain);
  try {
    app.parse(argc, argv);
    return myofem::dashboard::run(domain, o, open_browser);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "myofem-dashboard: error: %s\n", e.what());
    return 1;
  }
}
