#include "clients/dashboard/admission.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <cctype>
#include <cstring>

namespace myofem::dashboard {
namespace {

bool equal_constant_time(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

bool needs_token(const std::string& bind) {
  // Literal addresses only ("127.0.0.1.evil.example" starts like one and is not).
  in_addr v4{};
  if (inet_pton(AF_INET, bind.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) != 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, bind.c_str(), &v6) == 1) return !IN6_IS_ADDR_LOOPBACK(&v6);
  return bind != "localhost";
}

bool host_is_loopback(const std::string& host_header) {
  std::string h = host_header;
  if (!h.empty() && h[0] == '[') {
    const size_t close = h.find(']');
    h = h.substr(1, close == std::string::npos ? std::string::npos : close - 1);
  } else if (const size_t colon = h.find(':'); colon != std::string::npos) {
    h = h.substr(0, colon);
  }
  return !h.empty() && !needs_token(h);
}

std::string admission_refusal(const UpgradeRequest& r, const std::string& token) {
  const std::string host = lower(r.host);
  if (!r.origin.empty()) {
    std::string o = lower(r.origin);
    for (const char* scheme : {"http://", "https://"})
      if (o.rfind(scheme, 0) == 0) o = o.substr(std::strlen(scheme));
    if (host.empty() || o != host) return "origin " + r.origin + " is not host " + r.host;
  }
  if (token.empty()) {
    // No token (a loopback bind): the Host must name this machine too, or a page of a
    // DNS-rebinding site (evil.example resolving to 127.0.0.1) would pass the Origin check.
    if (!host_is_loopback(host)) return "host " + r.host + " is not this machine";
    return "";
  }
  if (r.token == nullptr || !equal_constant_time(r.token, token)) return "no or a wrong token";
  return "";
}

}  // namespace myofem::dashboard
