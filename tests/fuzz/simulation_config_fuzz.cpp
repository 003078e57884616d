// The simulation config (myofemd simulate --config, and each hosted muscle's).
#include "fuzz/fuzz_input.hpp"
#include "setup/simulation_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const myofem::fuzz::FuzzFile f(myofem::fuzz::as_text(data, size), "config", ".yaml");
  myofem::fuzz::expect_clean_refusal(f.path(), [&] { myofem::io::load_run_config(f.path()); });
  return 0;
}
