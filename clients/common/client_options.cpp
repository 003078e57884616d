#include "clients/common/client_options.hpp"

#include <cerrno>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "common/installed_paths.hpp"

namespace myofem::clients {

void add_domain_options(CLI::App& app, msgs::DomainSettings* s) {
  app.add_option("--domain-id", s->domain_id, "DDS domain id (0..230)")->capture_default_str();
  app.add_option("--dds-config", s->config_file,
                 "Cyclone DDS XML (default: CYCLONEDDS_URI, else the loopback config)");
}

msgs::DomainSettings resolve_domain(const msgs::DomainSettings& parsed) {
  msgs::DomainSettings s = parsed;
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (!s.config_file.empty() || (uri != nullptr && *uri != 0)) return s;
  // The checkout's loopback config, else the package's; neither: Cyclone's defaults.
  const std::string config =
      checkout_else_installed(MYOFEM_DEFAULT_DDS_CONFIG, "config/cyclonedds-loopback.xml");
  if (std::filesystem::exists(config)) s.config_file = config;
  return s;
}

int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_until_ns(int64_t t_ns) {
  const timespec ts{static_cast<time_t>(t_ns / 1000000000), static_cast<long>(t_ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace myofem::clients
