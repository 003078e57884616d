// The daemon's config (myofemd run --config).
#include "fuzz/fuzz_input.hpp"
#include "setup/daemon_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const myofem::fuzz::FuzzFile f(myofem::fuzz::as_text(data, size), "daemon", ".yaml");
  myofem::fuzz::expect_clean_refusal(f.path(), [&] { myofem::io::load_daemon_config(f.path()); });
  return 0;
}
