// The dashboard bridge's admission of a WebSocket upgrade: Origin, Host and ?token= as a
// browser (or anyone) sends them, and the server's token. Lines of the input: origin, host,
// token argument ("-" for none), server token. Admission must be total and never admit a wrong
// token or, without one, a host that is not loopback.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "clients/dashboard/admission.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string lines[4];
  const std::string_view text = myofem::fuzz::as_text(data, size);
  size_t at = 0;
  for (std::string& line : lines) {
    if (at > text.size()) break;
    const size_t end = std::min(text.find('\n', at), text.size());
    line = std::string(text.substr(at, end - at));
    at = end + 1;
  }
  const myofem::dashboard::UpgradeRequest r{lines[0], lines[1],
                                            lines[2] == "-" ? nullptr : lines[2].c_str()};
  const bool admitted = myofem::dashboard::admission_refusal(r, lines[3]).empty();
  const bool token_ok =
      lines[3].empty() || (r.token != nullptr && std::string(r.token) == lines[3]);
  std::string host = lines[1];
  for (char& ch : host) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const bool loopback_ok = !lines[3].empty() || myofem::dashboard::host_is_loopback(host);
  if (admitted && (!token_ok || !loopback_ok)) {
    std::fprintf(stderr, "fuzz: admitted host '%s' token '%s'\n", lines[1].c_str(),
                 lines[2].c_str());
    std::abort();
  }
  myofem::dashboard::needs_token(lines[0]);
  return 0;
}
